// Derivatives of the closed loop at an equilibrium: complex-step Jacobian
// (exact to round-off), a central-difference cross-check, and the projected
// Jacobian of paper eqs. 19-21 / companion eq. 66.
#pragma once

#include <Eigen/Core>
#include <complex>

#include "core/analysis/closed_loop_field.hpp"
#include "core/model/constraints.hpp"

namespace barsim {

using Matrix32 = Eigen::Matrix<double, state_index::kFull, state_index::kFull>;
using Vector32 = Eigen::Matrix<double, state_index::kFull, 1>;

/// Df(z) e_k = Im(f(z + i h e_k)) / h for every k: no subtractive
/// cancellation, so h can be tiny and the result is exact to round-off.
template <int N, typename F>
Eigen::Matrix<double, N, N> complex_step_jacobian(F&& f, const Eigen::Matrix<double, N, 1>& z) {
  constexpr double h = 1e-30;
  using Complex = std::complex<double>;
  Eigen::Matrix<double, N, N> D;
  for (int k = 0; k < N; ++k) {
    Eigen::Matrix<Complex, N, 1> zc = z.template cast<Complex>();
    zc(k) += Complex(0.0, h);
    D.col(k) = f(zc).imag() / h;
  }
  return D;
}

/// DZ^cl(z) by complex step.
Matrix32 closed_loop_jacobian(const Model& model, const ClosedLoopLaw& law, const SystemState& z);

/// DZ^cl(z) by central differences with step h (a cross-check only).
Matrix32 closed_loop_jacobian_fd(const Model& model, const ClosedLoopLaw& law, const SystemState& z, double h = 1e-6);

/// A = D(Z^cl + Z~)(z*) with Z~ of paper eq. 19: since Z^cl(z*) = 0,
/// A = (I - F'(F F')^-1 F) DZ^cl - lambda F'(F F')^-1 F with F = f'(z*)
/// (companion eq. 66). The 8 directions normal to the manifold get the
/// eigenvalue -lambda; the rest is the tangent dynamics.
Matrix32 projected_jacobian(const Matrix32& DZ, const ConstraintJacobian& F, double lambda);

}  // namespace barsim
