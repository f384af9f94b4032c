// Thrust saturation with attitude priority and the first-order motor lag
// (docs/model.md, "Actuators"); no equation of the papers, whose vehicles
// apply (u_j' r_j) r_j of companion eq. 30b exactly.

#include "core/sim/actuators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barsim {

Actuators::Actuators(const std::array<ActuatorSettings, kVehicles>& settings, double step) {
  if (!(step > 0.0)) throw std::invalid_argument(fmt::format("actuators: step = {} s: expected > 0", step));
  for (int j = 0; j < kVehicles; ++j) {
    const ActuatorSettings& s = settings[j];
    if (!(s.max_thrust > 0.0) || !(s.time_constant >= 0.0) || !std::isfinite(s.time_constant)) {
      throw std::invalid_argument(
          fmt::format("vehicle {}: max_thrust = {} N and motor_time_constant = {} s are "
                      "invalid: expected max_thrust > 0 and a finite time constant >= 0",
                      j + 1, s.max_thrust, s.time_constant));
    }
    Motor& m = motors_[j];
    m.max_thrust = s.max_thrust;
    m.decay = s.time_constant > 0.0 ? std::exp(-step / s.time_constant) : 0.0;
    // (tau / h)(1 - exp(-h / tau)), by expm1 so that a long time constant keeps its digits.
    m.average = s.time_constant > 0.0 ? -std::expm1(-step / s.time_constant) * s.time_constant / step : 0.0;
    m.limited = s.configured();
    configured_ = configured_ || m.limited;
  }
}

const std::array<Vector3, kVehicles>& Actuators::apply(const std::array<Vector3, kVehicles>& commanded) {
  for (int j = 0; j < kVehicles; ++j) {
    const Motor& m = motors_[j];
    if (!m.limited) {
      applied_[j] = commanded[j];
      continue;
    }
    const double f_cmd = commanded[j].norm();
    if (f_cmd > 0.0) direction_[j] = commanded[j] / f_cmd;
    const double f_sat = std::min(f_cmd, m.max_thrust);
    if (!started_) f_[j] = f_sat;
    // The exact solution of df/dt = (f_sat - f) / tau over the step: its
    // average, then its end value.
    const double f_avg = f_sat + (f_[j] - f_sat) * m.average;
    f_[j] = f_sat + (f_[j] - f_sat) * m.decay;
    // Unbounded and instant for this command: the command itself, to the bit.
    applied_[j] = f_avg == f_cmd ? commanded[j] : f_avg * direction_[j];
  }
  started_ = true;
  return applied_;
}

}  // namespace barsim
