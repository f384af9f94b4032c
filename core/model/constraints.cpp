// The 8 constraints f(z) of paper (Pereira, Roque, Dimarogonas, ICRA 2018) eq.
// 3, their Jacobian f'(z) and the residual of the mechanical ones.

#include "core/model/constraints.hpp"

#include <algorithm>
#include <cmath>

namespace barsim {

ConstraintJacobian constraint_jacobian(const Model& model, const SystemState& z) {
  using namespace state_index;
  ConstraintJacobian D = ConstraintJacobian::Zero();
  const Vector3 n = z.n();
  const Vector3 w = z.w();
  D.block<1, 3>(0, kN) = 2.0 * n.transpose();
  D.block<1, 3>(1, kN) = w.transpose();
  D.block<1, 3>(1, kW) = n.transpose();
  for (int i = 0; i < kVehicles; ++i) {
    const double d = model.d(i);
    const Vector3 e = cable_vector(model, z, i);
    const Vector3 rho = cable_relative_velocity(model, z, i);
    const int pi = kPVehicle + 3 * i;
    const int vi = kVVehicle + 3 * i;
    // |e_i|^2 - l_i^2
    D.block<1, 3>(2 + i, kP) = 2.0 * e.transpose();
    D.block<1, 3>(2 + i, kN) = 2.0 * d * e.transpose();
    D.block<1, 3>(2 + i, pi) = -2.0 * e.transpose();
    // e_i' rho_i, with d(w x n)/dn = S(w) and d(w x n)/dw = -S(n)
    D.block<1, 3>(4 + i, kP) = rho.transpose();
    D.block<1, 3>(4 + i, kN) = d * (rho.transpose() + e.transpose() * skew(w));
    D.block<1, 3>(4 + i, pi) = -rho.transpose();
    D.block<1, 3>(4 + i, kV) = e.transpose();
    D.block<1, 3>(4 + i, kW) = -d * e.transpose() * skew(n);
    D.block<1, 3>(4 + i, vi) = -e.transpose();
    // r_i' r_i - 1
    D.block<1, 3>(6 + i, kR + 3 * i) = 2.0 * z.r(i).transpose();
  }
  return D;
}

double constraint_residual(const Model& model, const MechanicalState& x, const CableModes& taut) {
  double worst = std::max(std::abs(x.n().norm() - 1.0), std::abs(x.n().dot(x.w())));
  for (int i = 0; i < kVehicles; ++i) {
    const Vector3 e = cable_vector(model, x, i);
    if (!taut[i]) {
      worst = std::max(worst, e.norm() - model.l(i));
      continue;
    }
    worst = std::max(worst, std::abs(e.norm() - model.l(i)));
    worst = std::max(worst, std::abs(e.dot(cable_relative_velocity(model, x, i))) / model.l(i));
  }
  return worst;
}

}  // namespace barsim
