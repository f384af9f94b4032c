// What barsim's processes say to each other, in barsim's own types: the
// vocabulary of the seam to the middleware (runtime/middleware.hpp). The
// nodes speak only these; each middleware converts them to and from its
// wire types in one place (runtime/cyclone/convert.cpp). docs/topics.md
// describes every field.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/control/vehicle_controller.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"
#include "core/sim/timeline.hpp"

namespace barsim::dds {

/// Who a status is from.
enum class Role : std::int32_t { kPlant = 1, kAgent = 2, kSupervisor = 3, kRecorder = 4, kLauncher = 5 };

/// A process's phase (docs/bridge.md has the state machine).
enum class Phase : std::int32_t {
  kStarting = 0,
  kReady = 1,
  kRunning = 2,
  kFailed = 3,
  kDone = 4,
  kStopped = 5,      ///< the run stopped on a physical fault
  kInterrupted = 6,  ///< stopped by SIGINT or SIGTERM
  kPaused = 7,       ///< lockstep plant: waiting for a lost vehicle's agent or the recorder
};

enum class ClockMode { kLockstep, kRealtime };
const char* clock_name(ClockMode clock);

/// A state's flags (PlantSample::flags).
enum StateFlag : std::uint32_t {
  kStateFinal = 1,     ///< the last step of the run: nothing is integrated after it
  kStateSlack = 2,     ///< a cable tension reached zero during the step that led here
  kStateEpilogue = 4,  ///< after the final state: no new state, `held` carries the answers to it
  kStateFault = 8,     ///< the step that led here broke the model: not a valid state; the run stops
};

/// How many states one trajectory batch holds at most.
inline constexpr std::size_t kTrajectoryBatch = 32;

/// A command as the plant held it over a step.
struct HeldCommand {
  std::int64_t step = -1;  ///< the state step it answered
  double age = 0.0;        ///< wall-clock age when applied [s]
  VehicleCommand command;
};

/// What the plant publishes for step k (barsim/state, and batched on barsim/trajectory).
struct PlantSample {
  std::int64_t step = 0;
  double t = 0.0;
  MechanicalState x;
  std::array<double, kVehicles> tension{};
  double residual = 0.0;
  std::array<HeldCommand, kVehicles> held;  ///< over step k-1; for the epilogue, the answers to step k
  std::uint32_t rejected_commands = 0;
  std::uint32_t flags = 0;  ///< StateFlag bits
};

/// A run of consecutive states (barsim/trajectory).
using StateBatch = std::vector<PlantSample>;

/// A vehicle command as it travels: who sent it and for which step (barsim/command).
struct CommandSample {
  int vehicle_id = 0;
  std::int64_t step = 0;
  std::uint32_t incarnation = 0;
  VehicleCommand command;
};

/// Conservative time management (barsim/time_grant).
struct TimeGrant {
  std::int64_t horizon_step = 0;
  double horizon_time = 0.0;  ///< horizon_step h [s]
  std::uint32_t setpoints_issued = 0;
  std::uint32_t disturbances_issued = 0;
};

/// The plant's progress (barsim/progress).
struct Progress {
  std::int64_t step = 0;
  double t = 0.0;
};

/// A process's health and phase (barsim/status; keyed by role, id and incarnation).
struct StatusMessage {
  Role role = Role::kPlant;
  int id = 0;  ///< vehicle id for agents, 0 otherwise
  std::uint32_t incarnation = 0;
  Phase phase = Phase::kStarting;
  std::int64_t step = 0;
  std::string origin;  ///< pid@host
  std::string message;
};

/// Which agent flies a vehicle (barsim/assignment).
struct AssignmentMessage {
  int vehicle_id = 0;
  std::uint32_t incarnation = 0;  ///< 0: nobody (the vehicle was lost)
  std::string origin;
  std::uint32_t epoch = 0;
};

enum class IncidentKind : std::int32_t { kFault = 1, kLost = 2, kRejoined = 3, kRefused = 4, kRowsLost = 5 };
/// "fault", "lost", "rejoined", "refused", "rows lost".
const char* incident_name(IncidentKind kind);

/// Something that happened to the run (barsim/incident).
struct IncidentMessage {
  std::int64_t step = 0;
  double t = 0.0;
  IncidentKind kind = IncidentKind::kFault;
  int vehicle_id = 0;    ///< 0 when not about a vehicle
  double latency = 0.0;  ///< detection latency of a lost vehicle [s]
  std::string message;
  std::int64_t last_step = 0;  ///< kRowsLost: the last state dropped (step: the first)
};

/// A vehicle's description (barsim/vehicle): what the scenario says of it,
/// its law's gains (NaN where they do not apply, e.g. a bridge's own law)
/// and the hover thrust u_j* of companion eq. 24 at the first setpoint.
struct VehicleDescription {
  int vehicle_id = 0;
  double mass = 0.0;
  double cable_length = 0.0;
  double attachment = 0.0;
  ControllerParameters controller;
  Vector3 hover_thrust = Vector3::Zero();
  std::string origin;
};

/// What the run is (barsim/run, in the lobby partition).
struct RunAnnouncement {
  std::string run_id;
  std::string supervisor;  ///< the supervisor's pid@host
  std::string scenario;
  ClockMode clock = ClockMode::kLockstep;
  double control_period = 0.0;
  std::int64_t last_step = 0;
  std::uint32_t setpoints_total = 0;
  std::uint32_t disturbances_total = 0;
  bool recorder = false;
};

/// How far the recorder got (barsim/recorded).
struct RecordedMessage {
  std::uint32_t incarnation = 0;
  std::int64_t rows = 0;
};

enum class ReportKind : std::int32_t { kSetpoint = 1, kDisturbance = 2, kCommand = 3 };
/// "setpoint", "disturbance", "command".
const char* report_name(ReportKind kind);

/// What a process did with an event or command it received (barsim/report).
struct EventReport {
  Role role = Role::kPlant;
  int id = 0;
  std::string origin;
  ReportKind kind = ReportKind::kSetpoint;
  std::uint32_t sequence = 0;
  bool applied = false;
  std::int64_t step = 0;
  std::string reason;
};

}  // namespace barsim::dds
