// The 8 constraints f of paper eq. 3 that define the state space, and their
// Jacobian f'(z). f is templated on the scalar (complex-step analysis).
#pragma once

#include <Eigen/Core>

#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

template <typename S>
using ConstraintVector = Eigen::Matrix<S, 8, 1>;
using ConstraintJacobian = Eigen::Matrix<double, 8, state_index::kFull>;

/// e_i = p + d_i n - p_i, the vector from vehicle i to its attachment point.
template <typename S, int N>
Vec3<S> cable_vector(const Model& model, const StateVectorT<S, N>& z, int i) {
  return z.p() + S(model.d(i)) * z.n() - z.p_vehicle(i);
}

/// rho_i = v + d_i S(w) n - v_i, the velocity of the attachment point relative to vehicle i.
template <typename S, int N>
Vec3<S> cable_relative_velocity(const Model& model, const StateVectorT<S, N>& z, int i) {
  return z.v() + S(model.d(i)) * cross<S>(z.w(), z.n()) - z.v_vehicle(i);
}

/// f(z) of paper eq. 3, in its order:
/// (n'n - 1, n'w, |e1|^2 - l1^2, |e2|^2 - l2^2, e1'rho1, e2'rho2, r1'r1 - 1, r2'r2 - 1).
template <typename S>
ConstraintVector<S> constraints(const Model& model, const SystemStateT<S>& z) {
  ConstraintVector<S> f;
  f(0) = dot<S>(z.n(), z.n()) - S(1);
  f(1) = dot<S>(z.n(), z.w());
  for (int i = 0; i < kVehicles; ++i) {
    const Vec3<S> e = cable_vector(model, z, i);
    f(2 + i) = dot(e, e) - S(model.l(i) * model.l(i));
    f(4 + i) = dot(e, cable_relative_velocity(model, z, i));
    f(6 + i) = dot<S>(z.r(i), z.r(i)) - S(1);
  }
  return f;
}

/// f'(z) in R^{8x32}, analytic.
ConstraintJacobian constraint_jacobian(const Model& model, const SystemState& z);

/// Largest violation of the mechanical constraints that hold in the cables'
/// mode, in physical units: |n| - 1, n'w [rad/s] and, for each taut cable,
/// |e_i| - l_i [m], e_i' rho_i / l_i [m/s]; for a slack cable, how far its
/// vehicle is beyond its length, max(0, |e_i| - l_i) [m].
double constraint_residual(const Model& model, const MechanicalState& x, const CableModes& taut = kBothTaut);

}  // namespace barsim
