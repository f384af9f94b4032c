// What barsim's processes say to each other, in barsim's own types: the
// vocabulary of the nodes' protocol pieces (command admission, the lockstep
// gate, the recording), which name no middleware type. Every field's place
// on the wire is listed once (runtime/transport/message_fields.hpp), and both
// middlewares' converters, made from that list, copy every value bit for bit.
// docs/topics.md describes every field.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/control/gains.hpp"
#include "core/control/saturation.hpp"
#include "core/control/vehicle_controller.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"
#include "core/run/step_record.hpp"

namespace barsim::dds {

/// Who a status is from (the wire's ROLE_*).
enum class Role : std::int32_t { kPlant = 1, kAgent = 2, kSupervisor = 3, kRecorder = 4, kLauncher = 5 };

/// A process's phase (the wire's PHASE_*; docs/bridge.md has an agent's
/// state machine).
enum class Phase : std::int32_t {
  kLost = -1,  ///< not on the wire: its status lost its liveliness before it finished (it died)
  kStarting = 0,
  kReady = 1,
  kRunning = 2,
  kFailed = 3,
  kDone = 4,
  kStopped = 5,      ///< the run stopped on a physical fault
  kInterrupted = 6,  ///< stopped by SIGINT or SIGTERM
  kPaused = 7,       ///< lockstep plant: waiting for a lost vehicle's agent or the recorder
};

/// Done, failed, stopped or interrupted: the process has finished.
bool terminal(Phase phase);
/// "starting", "ready", "running", "failed", "done", "stopped", "interrupted", "paused", "lost".
const char* phase_name(Phase phase);

/// A process's health and phase (barsim/status; one instance per process,
/// keyed by role, id and incarnation).
struct StatusMessage {
  Role role = Role::kPlant;
  int id = 0;  ///< the vehicle id for agents, 0 otherwise
  std::uint32_t incarnation = 0;
  Phase phase = Phase::kStarting;
  std::int64_t step = 0;
  std::string origin;  ///< pid@host
  std::string message;
};

/// The wall clock that SampleInfo::source_time_ns is on [ns since the epoch].
std::int64_t wall_clock_ns();

/// What a node learns of a sample besides its contents.
struct SampleInfo {
  bool valid_data = true;           ///< false: only an instance change (the key fields are set)
  bool alive = true;                ///< its instance has a live writer (false: the writer left or died)
  std::int64_t source_time_ns = 0;  ///< when it was written [ns since the epoch]
};

/// The run's clock (the wire's RUN_CLOCK_*).
enum class ClockMode : std::int32_t { kLockstep = 0, kRealtime = 1 };
/// "lockstep", "realtime".
const char* clock_name(ClockMode clock);

/// A command as the plant held it over a step.
struct HeldCommand {
  std::int64_t step = -1;  ///< the state step it answered; -1 before any
  double age = 0.0;        ///< wall-clock age when applied [s]
  VehicleCommand command;
};

/// PlantSample::flags (the wire's STATE_*).
inline constexpr std::uint32_t kStateFinal = 1;     ///< the last step of the run: nothing is integrated after it
inline constexpr std::uint32_t kStateSlack = 2;     ///< a cable is slack at this state (hybrid cables)
inline constexpr std::uint32_t kStateEpilogue = 4;  ///< after the final state: `held` carries the answers to it
inline constexpr std::uint32_t kStateFault = 8;     ///< the step that led here broke the model; the run stops

/// What the plant publishes for step k (barsim/state, and batched on barsim/trajectory).
struct PlantSample {
  std::int64_t step = 0;
  double t = 0.0;
  MechanicalState x;
  std::array<double, kVehicles> tension{};
  double residual = 0.0;
  double lateness = 0.0;                    ///< realtime: how late the plant began step k-1 after its deadline [s]
  std::array<HeldCommand, kVehicles> held;  ///< over step k-1; for the epilogue, the answers to step k
  std::uint32_t rejected_commands = 0;
  std::uint32_t flags = 0;
  /// The cables' modes at t_k and what happened to them in the step that
  /// ended at t_k (none at k = 0): Plant::cables(), bit for bit.
  CableStep cables;
};

/// The row of trajectory.csv for state k: the state (its cables included)
/// with the commands held over step k, which the next sample (state k+1, or
/// the epilogue) carries.
StepRecord step_record(const PlantSample& state, const PlantSample& next);

/// States as the plant batches them for the recorder (barsim/trajectory).
struct StateBatch {
  static constexpr std::size_t kCapacity = 32;  ///< the wire's TRAJECTORY_BATCH
  std::vector<PlantSample> states;              ///< at most kCapacity, in step order
};

/// A vehicle command as it travels: who sent it and for which step (barsim/command/N, N its vehicle).
struct CommandSample {
  int vehicle_id = 0;
  std::int64_t step = 0;
  std::uint32_t incarnation = 0;
  VehicleCommand command;
};

/// What a vehicle's law was given of state `step` (barsim/measurement/N, N its vehicle).
struct MeasurementSample {
  int vehicle_id = 0;
  std::int64_t step = 0;
  Measurement measured;
};

/// Conservative time management (barsim/time_grant): states up to
/// horizon_step may be published, and every event effective by then was
/// issued (the counts say how many).
struct TimeGrant {
  std::int64_t horizon_step = 0;
  double horizon_time = 0.0;  ///< horizon_step h [s]
  std::uint32_t setpoints_issued = 0;
  std::uint32_t disturbances_issued = 0;
};

/// How far the plant is (barsim/progress).
struct Progress {
  std::int64_t step = 0;
  double t = 0.0;              ///< [s]
  std::uint32_t recorder = 0;  ///< the incarnation of the recorder the plant records to; 0 before it has one
};

/// Which agent flies a vehicle (barsim/assignment; one instance per vehicle).
struct Assignment {
  int vehicle_id = 0;
  std::uint32_t incarnation = 0;  ///< of the assigned agent; 0 while the vehicle has none (lost)
  std::string origin;             ///< its pid@host
  std::uint32_t epoch = 0;        ///< one more at every assignment
};

/// What an incident is about (the wire's INCIDENT_*).
enum class IncidentKind : std::int32_t { kFault = 1, kLost = 2, kRejoined = 3, kRefused = 4, kRowsLost = 5 };
/// "fault", "lost", "rejoined", "refused", "rows lost" ("incident" for a value off the list).
const char* incident_name(IncidentKind kind);

/// Something that happened to the run (barsim/incident).
struct Incident {
  std::int64_t step = 0;
  double t = 0.0;  ///< sim time [s]
  IncidentKind kind = IncidentKind::kFault;
  int vehicle_id = 0;    ///< 0 when not about a vehicle
  double latency = 0.0;  ///< detection latency [s] (lost), else 0
  std::string message;
  std::int64_t last_step = 0;  ///< kRowsLost: the last state lost (step: the first); else step
};

/// A vehicle as its agent flies it (barsim/vehicle; one instance per vehicle).
struct VehicleDescription {
  int vehicle_id = 0;
  double mass = 0.0;          ///< [kg]
  double cable_length = 0.0;  ///< [m]
  double attachment = 0.0;    ///< d_j [m]
  VehicleGains gains;
  double bar_mass_estimate = 0.0;                               ///< [kg]
  double mass_estimate = 0.0;                                   ///< [kg]
  std::array<double, kSaturationChannels.size()> saturation{};  ///< sigma per channel, in the bit order of saturated
  Vector3 hover_thrust = Vector3::Zero();                       ///< u_j* [N] (companion eq. 24)
  std::string origin;
};

/// How far the recorder has written (barsim/recorded).
struct Recorded {
  std::uint32_t incarnation = 0;  ///< the recorder's
  std::int64_t rows = 0;          ///< rows 0 .. rows-1 are in the recording
};

/// What an event report is about (the wire's REPORT_*).
enum class ReportKind : std::int32_t { kSetpoint = 1, kDisturbance = 2, kCommand = 3 };
/// "setpoint", "disturbance", "command" ("kind N" off the list).
std::string report_name(ReportKind kind);

/// What a process did with an event or command it received (barsim/report).
struct EventReport {
  Role role = Role::kPlant;
  int id = 0;  ///< its vehicle id (agents), else 0
  std::string origin;
  ReportKind kind = ReportKind::kSetpoint;
  std::uint32_t sequence_number = 0;  ///< the event's number as received (0 for commands)
  bool applied = false;               ///< false: rejected
  std::int64_t step = 0;              ///< applied at this step; rejected while at this step
  std::string reason;                 ///< why it was rejected ("" when applied)
};

/// What the supervisor announced about the run (barsim/run).
struct RunAnnouncement {
  std::string run_id;
  std::uint32_t incarnation = 0;  ///< the announcing supervisor's
  std::int64_t announced_ns = 0;  ///< when it first announced [ns since the epoch]
  std::string scenario_digest;    ///< of its scenario file (core/scenario/scenario_digest.hpp)
  std::string supervisor;         ///< the supervisor's pid@host
  std::string scenario;
  ClockMode clock = ClockMode::kLockstep;
  double control_period = 0.0;
  std::int64_t last_step = 0;
  std::uint32_t setpoints_total = 0;
  std::uint32_t disturbances_total = 0;
  bool recorder = false;
  std::uint64_t seed = 0;  ///< the run's seed ([scenario] seed or --seed): every process must have it
};

}  // namespace barsim::dds
