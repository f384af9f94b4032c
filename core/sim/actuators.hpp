// What a vehicle's rotors can do with the thrust its controller commands: a
// bound on the thrust's magnitude (attitude priority: the direction is kept)
// and a first-order motor lag on that magnitude (docs/model.md, "Actuators").
// The controllers do not know of either.
#pragma once

#include <array>
#include <limits>

#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

struct ActuatorSettings {
  double max_thrust = std::numeric_limits<double>::infinity();  ///< f_max [N]; infinite: no bound
  double time_constant = 0.0;                                   ///< tau [s] of the motor lag; 0: instant
  bool configured() const { return max_thrust < std::numeric_limits<double>::infinity() || time_constant > 0.0; }
};

/// Both vehicles' rotors over a sequence of steps of length h. Per step,
/// vehicle j's commanded thrust c_j (held over the step) has the magnitude
/// f_cmd = |c_j| and the direction r_j = c_j / f_cmd; the rotors settle
/// towards f_sat = min(f_cmd, f_max) with df/dt = (f_sat - f) / tau, and
/// apply along r_j the step average of f, so the impulse over the step is
/// exact. f starts at the first step's f_sat (no start-up transient).
class Actuators {
 public:
  /// Throws std::invalid_argument for a bound that is not > 0, a negative
  /// time constant or a step that is not > 0.
  Actuators(const std::array<ActuatorSettings, kVehicles>& settings, double step);

  bool configured() const { return configured_; }
  /// The force each vehicle applies over the step (its step average), from
  /// the commanded thrusts; advances the motors to the step's end. A vehicle
  /// without limits applies its command unchanged. A zero command keeps the
  /// direction of the last non-zero one (e3 before any).
  const std::array<Vector3, kVehicles>& apply(const std::array<Vector3, kVehicles>& commanded);
  /// f_j, the magnitude of vehicle j's thrust now [N] (the first step's f_sat before it).
  double thrust_magnitude(int j) const { return f_[j]; }

 private:
  struct Motor {
    double max_thrust;
    double decay;    ///< exp(-h / tau), 0 without a lag
    double average;  ///< (tau / h) (1 - exp(-h / tau)), 0 without a lag
    bool limited;    ///< a bound or a lag
  };
  std::array<Motor, kVehicles> motors_{};
  bool configured_ = false;
  bool started_ = false;
  std::array<double, kVehicles> f_{0.0, 0.0};
  std::array<Vector3, kVehicles> direction_{kE3, kE3};
  std::array<Vector3, kVehicles> applied_{Vector3::Zero(), Vector3::Zero()};
};

}  // namespace barsim
