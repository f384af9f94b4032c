// Desired bar pose and the open-loop equilibria with no normal force on the
// bar (paper eqs. 9-10; companion eqs. 22-25 with F = 0).
#pragma once

#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// Desired bar pose. Angles in radians (SI inside; degrees only at the edges).
struct PoseSetpoint {
  Vector3 p_W = Vector3::Zero();  ///< p* [m]
  double yaw = 0.0;               ///< psi* [rad]
  double pitch = 0.0;             ///< theta* [rad]; the stability analysis covers theta* = 0
};

/// n = (cos(theta) cos(psi), cos(theta) sin(psi), sin(theta)) (paper Section VII).
Vector3 bar_direction(double yaw, double pitch);

/// Input that holds vehicle i at equilibrium for a bar of mass bar_mass and a
/// vehicle of mass vehicle_mass: (m_i + d_j/(d_j - d_i) m) g e3 (eq. 24).
Vector3 hover_input(const Model& model, int i, double bar_mass, double vehicle_mass);

/// u_i* of paper eq. 10 / companion eq. 24 with the true masses.
Vector3 equilibrium_input(const Model& model, int i);

/// p_i* = p* + d_i n* + l_i e3 (companion eq. 25).
Vector3 vehicle_target_position(const Model& model, const PoseSetpoint& setpoint, int i);

/// z* of paper eq. 9 for the setpoint, with r_i* = u_i*/|u_i*| = e3 and the
/// given integrator values (see control/integral_equilibrium.hpp).
SystemState equilibrium_state(const Model& model, const PoseSetpoint& setpoint,
                              const std::array<double, kVehicles>& xi);

}  // namespace barsim
