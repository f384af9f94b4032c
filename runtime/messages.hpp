// What barsim's processes say to each other, in barsim's own types: the
// vocabulary of the nodes' protocol pieces (command admission, the lockstep
// gate, the recording), which name no middleware type. The conversions to
// and from the wire types are in one place (runtime/convert.hpp); every
// value is copied bit for bit. docs/topics.md describes every field.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/control/vehicle_controller.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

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

/// What a node learns of a sample besides its contents.
struct SampleInfo {
  bool valid_data = true;           ///< false: only an instance change (the key fields are set)
  bool alive = true;                ///< its instance has a live writer (false: the writer left or died)
  std::int64_t source_time_ns = 0;  ///< when it was written [ns since the epoch]
};

enum class ClockMode { kLockstep, kRealtime };
/// "lockstep", "realtime".
const char* clock_name(ClockMode clock);

/// A command as the plant held it over a step.
struct HeldCommand {
  std::int64_t step = -1;  ///< the state step it answered; -1 before any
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
  std::uint32_t flags = 0;
};

/// A vehicle command as it travels: who sent it and for which step (barsim/command).
struct CommandSample {
  int vehicle_id = 0;
  std::int64_t step = 0;
  std::uint32_t incarnation = 0;
  VehicleCommand command;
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

/// What the supervisor announced about the run (barsim/run).
struct RunAnnouncement {
  std::string run_id;
  std::string supervisor;  ///< the supervisor's pid@host
  std::string scenario;
  int clock = 0;  ///< the wire's RUN_CLOCK_* value, checked against the process's own ClockMode
  double control_period = 0.0;
  std::int64_t last_step = 0;
  std::uint32_t setpoints_total = 0;
  std::uint32_t disturbances_total = 0;
  bool recorder = false;
};

}  // namespace barsim::dds
