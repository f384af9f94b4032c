// The project's topics: names, types and QoS, defined once (docs/topics.md
// explains each choice).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "idl/barsim.h"
#include "runtime/cyclone.hpp"

namespace barsim::dds {

/// How a topic's data is delivered.
enum class Delivery {
  /// Reliable, volatile; readers keep all, writers keep the last kStreamDepth
  /// per instance so that a write never blocks (they are written from
  /// Cyclone's delivery thread, which also processes the acknowledgements).
  /// Lossless in lockstep, where at most one sample per reader is in flight
  /// (state, command).
  kStream,
  /// Reliable, keep-all, volatile on both sides: lossless with flow control;
  /// written from a node's own thread only (trajectory).
  kRecording,
  kEvents,  ///< reliable, keep-all, transient-local: the whole history to late joiners (setpoint, disturbance,
            ///< incident)
  kLatest,  ///< reliable, keep-last 1 per instance, transient-local: the current value (grant, status, vehicle, run)
};

inline constexpr int32_t kStreamDepth = 32;

enum class Endpoint { kReader, kWriter };

/// Which partition a topic lives in: the run's own ("barsim.run.<run id>"),
/// or the lobby ("barsim.lobby") where supervisors announce their runs.
enum class Scope { kRun, kLobby };

inline constexpr const char* kLobbyPartition = "barsim.lobby";
/// The partition of a run's topics.
std::string run_partition(const std::string& run_id);

/// A topic's name, type, delivery and partition.
template <typename T>
struct TopicSpec {
  const char* name;
  Delivery delivery;
  Scope scope = Scope::kRun;
};

/// A process's two partitions; its topics are created in the one their spec names.
struct Partitions {
  const Partition* lobby = nullptr;
  const Partition* run = nullptr;
  const Partition& of(Scope scope) const;
};

/// Every topic of barsim, once, as X(spec, type, name, delivery, scope): the
/// TopicSpec constants the nodes use, the TopicTraits of their types and
/// kTopics (which the tests check against docs/topics.md) are all made
/// from this list.
// clang-format off
#define BARSIM_TOPICS(X)                                                             \
  X(kStateTopic,       SystemState,        "barsim/state",       kStream,    kRun)   \
  X(kTrajectoryTopic,  StateBatch,         "barsim/trajectory",  kRecording, kRun)   \
  X(kCommandTopic,     VehicleCommand,     "barsim/command",     kStream,    kRun)   \
  X(kSetpointTopic,    Setpoint,           "barsim/setpoint",    kEvents,    kRun)   \
  X(kDisturbanceTopic, Disturbance,        "barsim/disturbance", kEvents,    kRun)   \
  X(kGrantTopic,       TimeGrant,          "barsim/time_grant",  kLatest,    kRun)   \
  X(kProgressTopic,    Progress,           "barsim/progress",    kLatest,    kRun)   \
  X(kAssignmentTopic,  Assignment,         "barsim/assignment",  kLatest,    kRun)   \
  X(kIncidentTopic,    Incident,           "barsim/incident",    kEvents,    kRun)   \
  X(kStatusTopic,      Status,             "barsim/status",      kLatest,    kRun)   \
  X(kVehicleTopic,     VehicleDescription, "barsim/vehicle",     kLatest,    kRun)   \
  X(kRecordedTopic,    Recorded,           "barsim/recorded",    kLatest,    kRun)   \
  X(kReportTopic,      EventReport,        "barsim/report",      kEvents,    kRun)   \
  X(kRunTopic,         RunInfo,            "barsim/run",         kLatest,    kLobby)
// clang-format on

#define BARSIM_TOPIC_TRAITS(spec, type, name, delivery, scope)                              \
  template <>                                                                               \
  struct TopicTraits<barsim_msg_##type> {                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_##type##_desc; } \
  };
BARSIM_TOPICS(BARSIM_TOPIC_TRAITS)
#undef BARSIM_TOPIC_TRAITS

#define BARSIM_TOPIC_SPEC(spec, type, name, delivery, scope) \
  inline constexpr TopicSpec<barsim_msg_##type> spec{name, Delivery::delivery, Scope::scope};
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

/// Fills qos for a delivery kind and endpoint. `newest_only` turns a stream
/// reader into keep-last 1 (a realtime agent wants the newest state, not a backlog).
void apply_delivery(Qos& qos, Delivery delivery, Endpoint endpoint, bool newest_only = false);

/// A topic with its reader or writer, created with the topic's QoS.
template <typename T>
class Subscription {
 public:
  Subscription(const Partitions& p, const TopicSpec<T>& spec, bool newest_only = false)
      : topic_(p.of(spec.scope), spec.name, qos(spec, Endpoint::kReader, false)),
        reader_(p.of(spec.scope), topic_, qos(spec, Endpoint::kReader, newest_only)),
        condition_(reader_.handle()) {}
  Reader<T>& reader() { return reader_; }
  const Reader<T>& reader() const { return reader_; }
  dds_entity_t condition() const { return condition_.handle(); }

 private:
  static Qos qos(const TopicSpec<T>& spec, Endpoint endpoint, bool newest_only) {
    Qos q;
    apply_delivery(q, spec.delivery, endpoint, newest_only);
    return q;
  }
  Topic<T> topic_;
  Reader<T> reader_;
  ReadCondition condition_;
};

template <typename T>
class Publication {
 public:
  /// liveliness_lease > 0: the writer's liveliness is automatic with that
  /// lease, so readers see its instances go not-alive within about the lease
  /// when the process dies.
  Publication(const Partitions& p, const TopicSpec<T>& spec, double liveliness_lease = 0.0)
      : topic_(p.of(spec.scope), spec.name, qos(spec, Endpoint::kReader)),
        writer_(p.of(spec.scope), topic_, writer_qos(spec, liveliness_lease)) {}
  Writer<T>& writer() { return writer_; }
  const Writer<T>& writer() const { return writer_; }
  void write(const T& sample) { writer_.write(sample); }

 private:
  static Qos qos(const TopicSpec<T>& spec, Endpoint endpoint) {
    Qos q;
    apply_delivery(q, spec.delivery, endpoint);
    return q;
  }
  static Qos writer_qos(const TopicSpec<T>& spec, double liveliness_lease) {
    Qos q = qos(spec, Endpoint::kWriter);
    if (liveliness_lease > 0.0) q.liveliness_automatic(liveliness_lease);
    return q;
  }
  Topic<T> topic_;
  Writer<T> writer_;
};

}  // namespace barsim::dds
