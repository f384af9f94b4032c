// Equilibria for any pitch and normal force: paper (Pereira, Roque,
// Dimarogonas, ICRA 2018) eqs. 9-10, companion eqs. 22-23 (24-25 for F = 0),
// and the check that each cable pulls (companion Remark 6).

#include "core/model/equilibrium.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/model/units.hpp"

namespace barsim {

Vector3 bar_direction(double yaw, double pitch) {
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

Vector3 hover_input(const Model& model, int i, double bar_mass, double vehicle_mass) {
  const int j = 1 - i;
  const double share = model.d(j) / (model.d(j) - model.d(i));
  return (vehicle_mass + share * bar_mass) * model.g() * kE3;
}

Vector3 equilibrium_input(const Model& model, int i) { return hover_input(model, i, model.m(), model.m_vehicle(i)); }

Vector3 normal_force_input(const Model& model, int i, const PoseSetpoint& setpoint) {
  const double side = model.d(i) > 0.0 ? 1.0 : -1.0;
  return side * setpoint.normal_force * bar_direction(setpoint.yaw, setpoint.pitch);
}

Vector3 equilibrium_input(const Model& model, int i, const PoseSetpoint& setpoint) {
  return equilibrium_input(model, i) + normal_force_input(model, i, setpoint);
}

EquilibriumCable equilibrium_cable(const Model& model, int i, const PoseSetpoint& setpoint) {
  // The vehicle holds its own weight; the rest of its input pulls on its cable.
  const Vector3 pull = equilibrium_input(model, i, setpoint) - model.m_vehicle(i) * model.g() * kE3;
  const double norm = pull.norm();
  const double up = pull(2) > 0.0 ? 1.0 : -1.0;  // a level cable holds nothing up: not attainable
  return EquilibriumCable{norm > 0.0 ? Vector3(up * pull / norm) : kE3, up * norm};
}

std::optional<std::string> equilibrium_problem(const Model& model, const PoseSetpoint& setpoint) {
  for (int i = 0; i < kVehicles; ++i) {
    const double tension = equilibrium_cable(model, i, setpoint).tension;
    if (!(tension > 0.0)) {
      return fmt::format(
          "normal force {:.6g} N at pitch {:.6g} deg has no equilibrium with taut cables: cable {} would need a "
          "tension of {:.6g} N (vehicle {} below the bar; companion Remark 6)",
          setpoint.normal_force, setpoint.pitch * kDegreesPerRadian, i + 1, tension, i + 1);
    }
  }
  return std::nullopt;
}

Vector3 vehicle_target_position(const Model& model, const PoseSetpoint& setpoint, int i) {
  return setpoint.p_W + model.d(i) * bar_direction(setpoint.yaw, setpoint.pitch) +
         model.l(i) * equilibrium_cable(model, i, setpoint).n_W;
}

SystemState equilibrium_state(const Model& model, const PoseSetpoint& setpoint,
                              const std::array<double, kVehicles>& xi) {
  SystemState z;
  z.p() = setpoint.p_W;
  z.n() = bar_direction(setpoint.yaw, setpoint.pitch);
  for (int i = 0; i < kVehicles; ++i) {
    z.p_vehicle(i) = vehicle_target_position(model, setpoint, i);
    z.r(i) = equilibrium_input(model, i, setpoint).normalized();
    z.xi(i) = xi[i];
  }
  return z;
}

}  // namespace barsim
