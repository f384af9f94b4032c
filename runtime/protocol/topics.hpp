// The project's topics: names, message types and delivery, defined once
// (docs/topics.md explains each choice). Names no middleware: each
// middleware maps a delivery kind to its QoS and a message type to its wire
// type in its own folder (runtime/transport/cyclone/).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/sim/timeline.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::dds {

/// How a topic's data is delivered.
enum class Delivery {
  /// Reliable, volatile; readers keep all, writers keep the last kStreamDepth
  /// per instance so that a write never blocks (they are written from the
  /// middleware's delivery thread, which also processes the
  /// acknowledgements). Lossless in lockstep, where at most one sample per
  /// reader is in flight (state, command).
  kStream,
  /// Reliable, keep-all, volatile on both sides: lossless with flow control;
  /// written from a node's own thread only (trajectory).
  kRecording,
  kEvents,  ///< reliable, keep-all, transient-local: the whole history to late joiners (setpoint, disturbance,
            ///< incident, report)
  kLatest,  ///< reliable, keep-last 1 per instance, transient-local: the current value (grant, status, vehicle, run)
};

inline constexpr std::int32_t kStreamDepth = 32;

/// Which partition a topic lives in: the run's own ("barsim.run.<run id>"),
/// or the lobby ("barsim.lobby") where supervisors announce their runs.
enum class Scope { kRun, kLobby };

inline constexpr const char* kLobbyPartition = "barsim.lobby";
/// The partition of a run's topics.
std::string run_partition(const std::string& run_id);

/// A topic's name, message type, delivery and partition.
template <typename T>
struct TopicSpec {
  const char* name;
  Delivery delivery;
  Scope scope = Scope::kRun;
};

/// Every message type of barsim, once, as X(type, idl): type is barsim's
/// message type, idl the struct of idl/barsim.idl it travels as. The
/// middleware interface's endpoint factories and each middleware's wire types
/// are made from this list.
// clang-format off
#define BARSIM_MESSAGE_TYPES(X)                  \
  X(PlantSample,        SystemState)            \
  X(StateBatch,         StateBatch)             \
  X(CommandSample,      VehicleCommand)         \
  X(MeasurementSample,  VehicleMeasurement)     \
  X(SetpointEvent,      Setpoint)               \
  X(DisturbanceEvent,   Disturbance)            \
  X(TimeGrant,          TimeGrant)              \
  X(Progress,           Progress)               \
  X(Assignment,         Assignment)             \
  X(Incident,           Incident)               \
  X(StatusMessage,      Status)                 \
  X(VehicleDescription, VehicleDescription)     \
  X(Recorded,           Recorded)               \
  X(EventReport,        EventReport)            \
  X(RunAnnouncement,    RunInfo)
// clang-format on

/// Every topic of barsim, once, as X(spec, type, name, delivery, scope). The
/// TopicSpec constants the nodes use and kTopics (which the tests check
/// against docs/topics.md) are made from this list. Each vehicle's commands
/// have a topic of their own, so that DDS Security's permissions, which name
/// topics, can let agent N publish vehicle N's commands and no other
/// (docs/security.md).
// clang-format off
#define BARSIM_TOPICS(X)                                                                    \
  X(kStateTopic,       PlantSample,        "barsim/state",       kStream,    kRun)          \
  X(kTrajectoryTopic,  StateBatch,         "barsim/trajectory",  kRecording, kRun)          \
  X(kCommand1Topic,    CommandSample,      "barsim/command/1",   kStream,    kRun)          \
  X(kCommand2Topic,    CommandSample,      "barsim/command/2",   kStream,    kRun)          \
  X(kMeasurement1Topic, MeasurementSample, "barsim/measurement/1", kStream,  kRun)          \
  X(kMeasurement2Topic, MeasurementSample, "barsim/measurement/2", kStream,  kRun)          \
  X(kSetpointTopic,    SetpointEvent,      "barsim/setpoint",    kEvents,    kRun)          \
  X(kDisturbanceTopic, DisturbanceEvent,   "barsim/disturbance", kEvents,    kRun)          \
  X(kGrantTopic,       TimeGrant,          "barsim/time_grant",  kLatest,    kRun)          \
  X(kProgressTopic,    Progress,           "barsim/progress",    kLatest,    kRun)          \
  X(kAssignmentTopic,  Assignment,         "barsim/assignment",  kLatest,    kRun)          \
  X(kIncidentTopic,    Incident,           "barsim/incident",    kEvents,    kRun)          \
  X(kStatusTopic,      StatusMessage,      "barsim/status",      kLatest,    kRun)          \
  X(kVehicleTopic,     VehicleDescription, "barsim/vehicle",     kLatest,    kRun)          \
  X(kRecordedTopic,    Recorded,           "barsim/recorded",    kLatest,    kRun)          \
  X(kReportTopic,      EventReport,        "barsim/report",      kEvents,    kRun)          \
  X(kRunTopic,         RunAnnouncement,    "barsim/run",         kLatest,    kLobby)
// clang-format on

#define BARSIM_TOPIC_SPEC(spec, type, name, delivery, scope) \
  inline constexpr TopicSpec<type> spec{name, Delivery::delivery, Scope::scope};
BARSIM_TOPICS(BARSIM_TOPIC_SPEC)
#undef BARSIM_TOPIC_SPEC

/// A topic as the tests and tools see it.
struct TopicInfo {
  std::string_view name;
  Delivery delivery;
  Scope scope;
};
#define BARSIM_TOPIC_INFO(spec, type, name, delivery, scope) TopicInfo{name, Delivery::delivery, Scope::scope},
/// Every topic.
inline constexpr std::array kTopics{BARSIM_TOPICS(BARSIM_TOPIC_INFO)};
#undef BARSIM_TOPIC_INFO

/// The topic of vehicle vehicle_id's commands (1 or 2; anything else throws
/// std::out_of_range).
const TopicSpec<CommandSample>& command_topic(int vehicle_id);

/// The topic of vehicle vehicle_id's measurements (1 or 2; anything else
/// throws std::out_of_range).
const TopicSpec<MeasurementSample>& measurement_topic(int vehicle_id);

}  // namespace barsim::dds
