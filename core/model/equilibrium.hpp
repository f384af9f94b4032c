// Desired bar pose and normal force, and the open-loop equilibria they
// define (paper eqs. 9-10; companion eqs. 22-23, and 24-25 for F = 0).
#pragma once

#include <optional>
#include <string>

#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// Desired bar pose. Angles in radians (SI inside; degrees only at the edges).
struct PoseSetpoint {
  Vector3 p_W = Vector3::Zero();  ///< p* [m]
  double yaw = 0.0;               ///< psi* [rad]
  double pitch = 0.0;             ///< theta* [rad]
  /// F* [N]: the force along n* with which the vehicles pull the bar's ends
  /// apart (> 0: tension, < 0: compression; companion eqs. 16e and 22).
  double normal_force = 0.0;
};

/// n = (cos(theta) cos(psi), cos(theta) sin(psi), sin(theta)) (paper Section VII).
Vector3 bar_direction(double yaw, double pitch);

/// Input that holds vehicle i at equilibrium for a bar of mass bar_mass and a
/// vehicle of mass vehicle_mass: (m_i + d_j/(d_j - d_i) m) g e3 (eq. 24).
Vector3 hover_input(const Model& model, int i, double bar_mass, double vehicle_mass);

/// u_i* of paper eq. 10 / companion eq. 24 with the true masses (F* = 0).
Vector3 equilibrium_input(const Model& model, int i);

/// The part of u_i,gamma that pulls the bar's end: +-F* n* (companion eq.
/// 22), + for the vehicle on the positive side of the bar's centre (d_i > 0),
/// so that F* > 0 is tension whichever vehicle is where.
Vector3 normal_force_input(const Model& model, int i, const PoseSetpoint& setpoint);

/// u_i,gamma of companion eq. 22 with the true masses.
Vector3 equilibrium_input(const Model& model, int i, const PoseSetpoint& setpoint);

/// Vehicle i's cable at the equilibrium: u_i,gamma - m_i g e3 = T_i n_i
/// (companion eq. 23c), with n_i the unit vector from the bar to the vehicle
/// taken upward, and T_i its tension; T_i <= 0 where no such equilibrium
/// exists with a cable (companion Remark 6).
struct EquilibriumCable {
  Vector3 n_W = kE3;     ///< n_i, e3' n_i >= 0
  double tension = 0.0;  ///< T_i [N]
};
EquilibriumCable equilibrium_cable(const Model& model, int i, const PoseSetpoint& setpoint);

/// Why the setpoint has no equilibrium a cable can hold (a cable would need
/// a tension <= 0, companion Remark 6), or nothing when it has one.
std::optional<std::string> equilibrium_problem(const Model& model, const PoseSetpoint& setpoint);

/// p_i,gamma = p* + d_i n* + l_i n_i (companion eq. 23c; eq. 25 for F* = 0).
Vector3 vehicle_target_position(const Model& model, const PoseSetpoint& setpoint, int i);

/// z_gamma of companion eq. 23 for the setpoint, with r_i = u_i,gamma /
/// |u_i,gamma| and the given integrator values (see
/// control/integral_equilibrium.hpp).
SystemState equilibrium_state(const Model& model, const PoseSetpoint& setpoint,
                              const std::array<double, kVehicles>& xi);

}  // namespace barsim
