// The open-loop vector field Z(z, u) on R^32 of paper eq. 5 (companion
// eqs. 30b and 40b): kinematics, dynamics under the thrust u_bar_i =
// (u_i' r_i) r_i (errata E1), the attitude inner loop (eq. 6) and the
// vertical integrators xi_i' = e3'(p_i - p_i*) (eq. 7). A vehicle with an
// infinite attitude gain is fully actuated: its thrust is u_i.
#pragma once

#include <array>
#include <cmath>

#include "core/model/attitude_loop.hpp"
#include "core/model/dynamics.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

/// What the open-loop field needs from each vehicle's onboard stack.
struct VehicleLoopParameters {
  double k_r = 0.0;            ///< attitude gain [1/s]; infinite: fully actuated (thrust u, r' = 0)
  double target_height = 0.0;  ///< e3' p_i* [m], the integrator's reference
};

template <typename S>
SystemStateT<S> open_loop_field(const Model& model, const std::array<VehicleLoopParameters, kVehicles>& vehicles,
                                const SystemStateT<S>& z, const std::array<Vec3<S>, kVehicles>& u,
                                const LoadsT<S>& disturbance = {}) {
  LoadsT<S> loads = disturbance;
  for (int i = 0; i < kVehicles; ++i) {
    loads.vehicle_force[i] += std::isinf(vehicles[i].k_r) ? u[i] : thrust_from_input<S>(u[i], z.r(i));
  }
  const MechanicalStateT<S> dx = mechanical_derivative(model, z.mechanical(), loads);
  SystemStateT<S> dz;
  dz.x.template head<state_index::kMechanical>() = dx.x;
  for (int i = 0; i < kVehicles; ++i) {
    // A fully-actuated vehicle's attitude has no dynamics of its own: the
    // analysis leaves its r_i out (core/analysis/loop_states.hpp).
    if (!std::isinf(vehicles[i].k_r)) dz.r(i) = attitude_rate<S>(vehicles[i].k_r, z.r(i), u[i]);
    dz.xi(i) = z.p_vehicle(i)(2) - S(vehicles[i].target_height);
  }
  return dz;
}

}  // namespace barsim
