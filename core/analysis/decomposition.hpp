// The similarity transform of paper eq. 22 / companion eq. 74 that breaks the
// projected Jacobian into the six motions, with the Krylov pieces as rows
// nu' A^k (errata E9), and the coupling blocks F_x, F_y, F_z read off P A P^-1.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/analysis/jacobian.hpp"
#include "core/analysis/predicted_blocks.hpp"

namespace barsim {

struct Decomposition {
  Matrix32 P;                            ///< rows: P_z, P_theta, P_x, P_delta, P_y, P_psi (Krylov), then f'(z*)
  Matrix32 T;                            ///< P A P^-1
  std::array<Eigen::MatrixXd, 6> block;  ///< diagonal blocks, indexed by Motion
  Eigen::VectorXd F_x;                   ///< row x^(4) of the (x, delta) coupling block (paper eq. 24), R^3
  Eigen::VectorXd F_y;                   ///< row y^(4) of the (y, psi) coupling block (eq. 28), R^5
  Eigen::VectorXd F_z;                   ///< row z^(1) of the (z, theta) coupling block (eq. 29), R^3
  /// Largest entry of T that the decomposition says is zero structurally:
  /// between the vertical, longitudinal and lateral groups, below them in
  /// the constraint rows, and the shift rows of each block's coupling.
  double structural_residual = 0.0;
  /// Largest |T - (-lambda I)| over the 8x8 constraint block.
  double constraint_block_residual = 0.0;
};

/// First row of each motion block in P (z: 0, theta: 3, x: 6, delta: 11, y: 14, psi: 19).
int motion_offset(Motion motion);

Decomposition decompose(const Model& model, const Matrix32& A, const ConstraintJacobian& F, double lambda);

}  // namespace barsim
