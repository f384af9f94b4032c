// The Jacobian DZ^cl(z*) by complex step (and central differences), and the
// projected Jacobian A of paper (Pereira, Roque, Dimarogonas, ICRA 2018) eqs.
// 19-21 and companion eq. 66, with lambda free (errata E10).

#include "core/analysis/jacobian.hpp"

#include <Eigen/LU>

namespace barsim {

Matrix32 closed_loop_jacobian(const Model& model, const ClosedLoopLaw& law, const SystemState& z) {
  using Complex = std::complex<double>;
  using VectorC = Eigen::Matrix<Complex, state_index::kFull, 1>;
  return complex_step_jacobian<state_index::kFull>(
      [&](const VectorC& zc) { return closed_loop_field<Complex>(model, law, SystemStateT<Complex>(zc)).x; }, z.x);
}

Matrix32 closed_loop_jacobian_fd(const Model& model, const ClosedLoopLaw& law, const SystemState& z, double h) {
  Matrix32 D;
  for (int k = 0; k < state_index::kFull; ++k) {
    SystemState plus = z, minus = z;
    plus.x(k) += h;
    minus.x(k) -= h;
    D.col(k) =
        (closed_loop_field<double>(model, law, plus).x - closed_loop_field<double>(model, law, minus).x) / (2.0 * h);
  }
  return D;
}

Matrix32 projected_jacobian(const Matrix32& DZ, const ConstraintJacobian& F, double lambda) {
  const Eigen::Matrix<double, state_index::kFull, 8> pseudo_inverse = F.transpose() * (F * F.transpose()).inverse();
  const Matrix32 normal_projector = pseudo_inverse * F;
  return (Matrix32::Identity() - normal_projector) * DZ - lambda * normal_projector;
}

}  // namespace barsim
