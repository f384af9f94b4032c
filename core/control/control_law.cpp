// One vehicle's law: paper (Pereira, Roque, Dimarogonas, ICRA 2018) eq. 12,
// companion eqs. 36-37 and 43, bounded as in companion eq. 48, with the
// integral sign of errata E3 and the yaw term of errata E5; its target
// p_j,gamma (companion eq. 23c) and feedforward (companion eq. 22).

#include "core/control/control_law.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace barsim {

VehicleTarget make_vehicle_target(const Model& model, int j, const PoseSetpoint& setpoint,
                                  const ControllerParameters& parameters) {
  VehicleTarget t;
  t.n_star = bar_direction(setpoint.yaw, setpoint.pitch);
  const Vector3 horizontal(t.n_star(0), t.n_star(1), 0.0);  // Pi(e3) n*
  const double h = horizontal.norm();                       // sqrt(1 - (e3' n*)^2)
  if (!(h > 1e-9)) {
    throw std::invalid_argument(
        fmt::format("setpoint pitch = {} rad is invalid: the law needs a bar that is not vertical (|pitch| < pi/2)",
                    setpoint.pitch));
  }
  t.R.col(0) = horizontal / h;
  t.R.col(1) = cross<double>(kE3, t.n_star) / h;  // S(e3) n* / sqrt(1 - (e3' n*)^2)
  t.R.col(2) = kE3;
  t.p_target = vehicle_target_position(model, setpoint, j);
  // Companion eq. 36: u_j,gamma of eq. 22 with the estimated masses; its
  // normal-force part is model independent (footnote 10).
  t.u_feedforward = hover_input(model, j, parameters.bar_mass_estimate, parameters.vehicle_mass_estimate) +
                    normal_force_input(model, j, setpoint);
  return t;
}

}  // namespace barsim
