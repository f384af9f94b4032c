// Newton-Euler dynamics of the bar and the two point-mass vehicles on their
// cables (paper eq. 5 Z_k, Z_d; companion eqs. 4, 10) and the cable tensions
// that keep the taut cables at their lengths (companion eq. 13, generalised
// to external disturbance loads and to a slack cable, which pulls with 0).
#pragma once

#include <array>

#include "core/model/constraints.hpp"
#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// Forces acting on the bodies besides gravity and the cables (world frame).
template <typename S>
struct LoadsT {
  /// Total force on each vehicle: its thrust u_bar_i (companion 30b) plus any
  /// disturbance [N].
  std::array<Vec3<S>, kVehicles> vehicle_force{Vec3<S>::Zero(), Vec3<S>::Zero()};
  Vec3<S> bar_force = Vec3<S>::Zero();   ///< disturbance on the bar at its centre [N]
  Vec3<S> bar_torque = Vec3<S>::Zero();  ///< disturbance torque on the bar [N m]; the part along n is ignored
};
using Loads = LoadsT<double>;

/// The linear system M(z_p) T = b of companion eq. 13 whose solution T holds
/// both cable lengths: (M T - b)_i / m is the second time derivative of
/// cable i's length when the cables pull with T (>= 0: not lengthening). M is
/// symmetric positive definite. With zero disturbances b is eq. 13c with u_i
/// replaced by the thrust u_bar_i (errata E2); disturbances enter b the same
/// way the thrust and the bar's own motion do.
template <typename S>
struct CableSystemT {
  S M[kVehicles][kVehicles];
  std::array<S, kVehicles> b;
};

template <typename S>
CableSystemT<S> cable_system(const Model& model, const MechanicalStateT<S>& x, const LoadsT<S>& loads) {
  const S m(model.m());
  const S J(model.J());
  const Vec3<S> n = x.n();
  const Vec3<S> w = x.w();
  const Vec3<S> w_w_n = cross<S>(w, cross<S>(w, n));
  const Vec3<S> torque_arm = cross<S>(loads.bar_torque, n);
  std::array<Vec3<S>, kVehicles> n_cable;  // n_i = (p_i - (p + d_i n)) / l_i, eq. 9a
  std::array<Vec3<S>, kVehicles> a;        // S(n) n_i
  CableSystemT<S> system;
  for (int i = 0; i < kVehicles; ++i) {
    n_cable[i] = -cable_vector(model, x, i) / S(model.l(i));
    a[i] = cross<S>(n, n_cable[i]);
    const Vec3<S> rho = cable_relative_velocity(model, x, i);
    const S d(model.d(i));
    system.b[i] = m / S(model.m_vehicle(i)) * dot(n_cable[i], loads.vehicle_force[i]) +
                  m * dot(rho, rho) / S(model.l(i)) - m * d * dot(n_cable[i], w_w_n) -
                  dot(n_cable[i], loads.bar_force) - m * d / J * dot(n_cable[i], torque_arm);
  }
  // M(z_p) of eq. 13b.
  for (int i = 0; i < kVehicles; ++i) {
    for (int j = 0; j < kVehicles; ++j) {
      system.M[i][j] = dot(n_cable[i], n_cable[j]) + m * S(model.d(i) * model.d(j)) / J * dot(a[i], a[j]);
    }
    system.M[i][i] += m / S(model.m_vehicle(i)) * dot(n_cable[i], n_cable[i]);
  }
  return system;
}

/// Cable tensions T_1, T_2 [N] (companion eq. 13) with the given cables taut:
/// the unique values for which the second time derivative of each taut
/// cable's length vanishes; a slack cable pulls with 0. Both taut: eq. 13
/// solved by Cramer's rule; one taut: its row alone, M_ii T_i = b_i.
template <typename S>
std::array<S, kVehicles> cable_tensions(const Model& model, const MechanicalStateT<S>& x, const LoadsT<S>& loads,
                                        const CableModes& taut = kBothTaut) {
  if (!taut[0] && !taut[1]) return {S(0), S(0)};
  const CableSystemT<S> c = cable_system(model, x, loads);
  if (taut[0] && taut[1]) {
    const S det = c.M[0][0] * c.M[1][1] - c.M[0][1] * c.M[1][0];
    return {(c.M[1][1] * c.b[0] - c.M[0][1] * c.b[1]) / det, (c.M[0][0] * c.b[1] - c.M[1][0] * c.b[0]) / det};
  }
  const int i = taut[0] ? 0 : 1;
  std::array<S, kVehicles> T{S(0), S(0)};
  T[i] = c.b[i] / c.M[i][i];
  return T;
}

/// Time derivative of the mechanical state (kinematics Z_k and dynamics Z_d
/// of paper eq. 5) under the given loads, with only the taut cables'
/// constraints: a slack cable's vehicle flies on its own forces, and a bar
/// with both cables slack flies ballistically. Writes the tensions if asked.
template <typename S>
MechanicalStateT<S> mechanical_derivative(const Model& model, const MechanicalStateT<S>& x, const LoadsT<S>& loads,
                                          std::array<S, kVehicles>* tensions_out = nullptr,
                                          const CableModes& taut = kBothTaut) {
  const std::array<S, kVehicles> T = cable_tensions(model, x, loads, taut);
  if (tensions_out != nullptr) *tensions_out = T;
  const S m(model.m());
  const S J(model.J());
  const Vec3<S> n = x.n();
  const Vec3<S> g_W(S(0), S(0), S(-model.g()));

  MechanicalStateT<S> dx;
  dx.p() = x.v();
  dx.n() = cross<S>(x.w(), n);
  Vec3<S> force_bar = loads.bar_force;
  Vec3<S> torque_bar = loads.bar_torque - n * dot(n, loads.bar_torque) / dot(n, n);
  for (int i = 0; i < kVehicles; ++i) {
    // A slack cable's T_i is 0: its vehicle flies on its own forces.
    const Vec3<S> n_i = -cable_vector(model, x, i) / S(model.l(i));
    const Vec3<S> tension_i = T[i] * n_i;  // T_i of eq. 9b
    force_bar += tension_i;
    torque_bar += S(model.d(i)) * cross<S>(n, tension_i);
    dx.p_vehicle(i) = x.v_vehicle(i);
    dx.v_vehicle(i) = (loads.vehicle_force[i] - tension_i) / S(model.m_vehicle(i)) + g_W;
  }
  dx.v() = force_bar / m + g_W;
  dx.w() = torque_bar / J;
  return dx;
}

/// Thrust of a vehicle whose thrust direction is r and whose desired force is
/// u: u_bar = (u' r) r (companion eq. 30b; errata E1).
template <typename S>
Vec3<S> thrust_from_input(const Vec3<S>& u, const Vec3<S>& r) {
  return dot(u, r) * r;
}

}  // namespace barsim
