// The similarity P of paper (Pereira, Roque, Dimarogonas, ICRA 2018) eq. 22 and
// companion eq. 74, its Krylov pieces as rows nu' A^k (errata E9), and the
// blocks of P A P^-1: the diagonal ones and the couplings F_x, F_y, F_z of
// paper eqs. 24, 28, 29.

#include "core/analysis/decomposition.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace barsim {
namespace {

using state_index::kFull;
using RowVector32 = Eigen::Matrix<double, 1, kFull>;

RowVector32 unit_row(int k) {
  RowVector32 e = RowVector32::Zero();
  e(k) = 1.0;
  return e;
}

/// nu' for each motion (paper eq. 22, with errata E9: rows, not columns).
RowVector32 seed_row(const Model& model, Motion motion) {
  const double d1 = model.d(0), d2 = model.d(1);
  const int xi1 = state_index::kXi, xi2 = state_index::kXi + 1;
  switch (motion) {
    case Motion::kZ:
      return (d2 * unit_row(xi1) - d1 * unit_row(xi2)) / (d2 - d1);
    case Motion::kTheta:
      return (unit_row(xi1) - unit_row(xi2)) / (d2 - d1);
    case Motion::kX:
      return unit_row(state_index::kP);
    case Motion::kDelta:
      return unit_row(state_index::kPVehicle) - unit_row(state_index::kPVehicle + 3);
    case Motion::kY:
      return unit_row(state_index::kP + 1);
    case Motion::kPsi:
      return unit_row(state_index::kN + 1);
  }
  return RowVector32::Zero();
}

/// Index of the motion group (vertical 0, longitudinal 1, lateral 2) of a row or column of T.
int group_of(int index) {
  if (index < motion_offset(Motion::kX)) return 0;
  if (index < motion_offset(Motion::kY)) return 1;
  if (index < 24) return 2;
  return 3;
}

}  // namespace

int motion_offset(Motion motion) {
  int offset = 0;
  for (Motion m : kMotions) {
    if (m == motion) return offset;
    offset += motion_order(m);
  }
  return offset;
}

Decomposition decompose(const Model& model, const Matrix32& A, const ConstraintJacobian& F, double lambda) {
  Decomposition d;
  for (Motion motion : kMotions) {
    RowVector32 row = seed_row(model, motion);
    for (int k = 0; k < motion_order(motion); ++k) {
      d.P.row(motion_offset(motion) + k) = row;
      row = row * A;
    }
  }
  d.P.bottomRows<8>() = F;
  d.T = d.P * A * d.P.inverse();

  for (Motion motion : kMotions) {
    const int o = motion_offset(motion), n = motion_order(motion);
    d.block[static_cast<size_t>(motion)] = d.T.block(o, o, n, n);
  }
  const auto coupling_row = [&](Motion row_motion, Motion column_motion) {
    const int last = motion_offset(row_motion) + motion_order(row_motion) - 1;
    return Eigen::VectorXd(d.T.block(last, motion_offset(column_motion), 1, motion_order(column_motion)).transpose());
  };
  d.F_z = coupling_row(Motion::kZ, Motion::kTheta);
  d.F_x = coupling_row(Motion::kX, Motion::kDelta);
  d.F_y = coupling_row(Motion::kY, Motion::kPsi);

  // Everything outside the three groups' diagonal blocks and the constraint
  // rows' own block must vanish in the bottom-left and between groups; inside
  // a group, only the last row of the upper-right coupling may be non-zero.
  double structural = 0.0;
  for (int i = 0; i < kFull; ++i) {
    for (int j = 0; j < 24; ++j) {
      if (group_of(i) != group_of(j)) structural = std::max(structural, std::abs(d.T(i, j)));
    }
  }
  for (auto [upper, lower] :
       {std::pair{Motion::kZ, Motion::kTheta}, {Motion::kX, Motion::kDelta}, {Motion::kY, Motion::kPsi}}) {
    const int o = motion_offset(upper), n = motion_order(upper);
    const Eigen::MatrixXd shift_rows = d.T.block(o, motion_offset(lower), n - 1, motion_order(lower));
    structural = std::max(structural, shift_rows.cwiseAbs().maxCoeff());
  }
  d.structural_residual = structural;
  d.constraint_block_residual =
      (d.T.bottomRightCorner<8, 8>() + lambda * Eigen::Matrix<double, 8, 8>::Identity()).cwiseAbs().maxCoeff();
  return d;
}

}  // namespace barsim
