// One sample of a run: what the plant published for step k and what each
// vehicle answered; and what the processes did with the run's events. The in-process loop builds it directly; the
// distributed recorder builds it from the topics. Both write it the same way.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/control/vehicle_controller.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"
#include "core/sim/cable_events.hpp"

namespace barsim {

struct StepRecord {
  std::int64_t step = 0;
  double t = 0.0;  ///< k h [s]
  MechanicalState x;
  std::array<VehicleCommand, kVehicles> command;
  std::array<double, kVehicles> tension{};  ///< at t_k under the thrust of the previous step [N]
  double residual = 0.0;                    ///< constraint_residual(x)
  /// The cables' modes at t_k and what happened to them in the step that
  /// ended at t_k (none at k = 0).
  CableStep cables;
};

/// A process applied an event (a setpoint, a disturbance pulse) at a step.
struct AppliedEvent {
  std::string kind;  ///< "setpoint" or "disturbance"
  std::uint32_t sequence = 0;
  std::int64_t step = 0;
  std::string by;      ///< "agent 1", "agent 2", "plant"
  std::string origin;  ///< its pid@host ("in-process" for barsim sim)
};

/// A process refused an event or command it received, and why.
struct RejectedSample {
  std::string kind;            ///< "setpoint", "disturbance" or "command"
  std::uint32_t sequence = 0;  ///< the number it claimed (0 for commands)
  std::int64_t step = 0;       ///< where the process was
  std::string by;
  std::string origin;
  std::string reason;
};

}  // namespace barsim
