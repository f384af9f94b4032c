#include "core/model/equilibrium.hpp"

#include <cmath>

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

Vector3 vehicle_target_position(const Model& model, const PoseSetpoint& setpoint, int i) {
  return setpoint.p_W + model.d(i) * bar_direction(setpoint.yaw, setpoint.pitch) + model.l(i) * kE3;
}

SystemState equilibrium_state(const Model& model, const PoseSetpoint& setpoint,
                              const std::array<double, kVehicles>& xi) {
  SystemState z;
  z.p() = setpoint.p_W;
  z.n() = bar_direction(setpoint.yaw, setpoint.pitch);
  for (int i = 0; i < kVehicles; ++i) {
    z.p_vehicle(i) = vehicle_target_position(model, setpoint, i);
    z.r(i) = equilibrium_input(model, i).normalized();
    z.xi(i) = xi[i];
  }
  return z;
}

}  // namespace barsim
