// When the model stops describing the world: with rigid cables, a cable
// whose tension reaches zero (slack: the rigid-link model of the paper no
// longer holds); with hybrid cables, more switching events in a step than it
// can hold; a state that is no longer finite or has run away. The in-process loop and
// the plant node stop the run on the first such fault.
#pragma once

#include <optional>
#include <string>

#include "core/sim/plant.hpp"

namespace barsim {

/// Bounds beyond which the state is taken to have diverged.
struct DivergenceLimits {
  double position = 1000.0;  ///< |p|, |p_i| [m]
  double speed = 100.0;      ///< |v|, |v_i| [m/s]
  double rate = 100.0;       ///< |w| [rad/s]
};

struct PhysicsFault {
  double t = 0.0;        ///< end of the step in which it happened [s]
  std::string quantity;  ///< e.g. "T2", "|v1|", "state"
  double value = 0.0;
  std::string message;  ///< names the time, the cable or quantity and the value
};

/// Checks a completed step: tensions over its RK4 stages, then the state at
/// its end (time t).
std::optional<PhysicsFault> check_physics(const MechanicalState& x, const StepDiagnostics& step, double t,
                                          const DivergenceLimits& limits = {});

}  // namespace barsim
