// The blocks the companion predicts for base gains at theta* = 0, F* = 0: A_x,
// A_delta of companion eq. 87, A_y, A_psi of companion eq. 93, A_z, A_theta of
// companion eq. 99 (errata E6-E8).

#include "core/analysis/predicted_blocks.hpp"

#include <algorithm>

#include "core/analysis/routh.hpp"

namespace barsim {

std::string_view motion_name(Motion motion) {
  switch (motion) {
    case Motion::kZ:
      return "z";
    case Motion::kTheta:
      return "theta";
    case Motion::kX:
      return "x";
    case Motion::kDelta:
      return "delta";
    case Motion::kY:
      return "y";
    case Motion::kPsi:
      return "psi";
  }
  return "?";
}

int motion_order(Motion motion) {
  switch (motion) {
    case Motion::kX:
    case Motion::kY:
    case Motion::kPsi:
      return 5;
    default:
      return 3;
  }
}

PredictedBlocks predicted_blocks(const MotionConstants& c, const BaseGains& k) {
  const auto vertical = [&](double gamma) {
    Eigen::VectorXd a(3);
    a << gamma * k.ki_z, gamma * k.kp_z, gamma * k.kd_z;
    return companion_matrix(a);
  };
  PredictedBlocks b;
  b.block[static_cast<size_t>(Motion::kZ)] = vertical(c.gamma_z);
  b.block[static_cast<size_t>(Motion::kTheta)] = vertical(c.gamma_theta);
  b.block[static_cast<size_t>(Motion::kX)] = gamma5(c.q_x, c.f_p_x, k.k_r, k.kp_x, k.kd_x);
  b.block[static_cast<size_t>(Motion::kDelta)] = gamma3(c.f_p_delta, k.k_r, k.kp_x, k.kd_x);
  b.block[static_cast<size_t>(Motion::kY)] = gamma5(c.q_y, c.f_p_y, k.k_r, k.kp_y, k.kd_y);
  b.block[static_cast<size_t>(Motion::kPsi)] = gamma5(c.q_psi, c.f_p_psi, k.k_r, k.kp_y, k.kd_y);
  return b;
}

double block_mismatch(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& predicted) {
  return (actual - predicted).cwiseAbs().maxCoeff() / std::max(1.0, predicted.cwiseAbs().maxCoeff());
}

}  // namespace barsim
