// The blocks the theory predicts for the decoupled motions at theta* = 0,
// F* = 0 (companion eqs. 87, 93, 99; errata E6-E8) for base gains.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "core/control/gains.hpp"
#include "core/control/motion_constants.hpp"

namespace barsim {

/// The six motions in the order of the similarity matrix P (paper eq. 22).
enum class Motion { kZ, kTheta, kX, kDelta, kY, kPsi };
inline constexpr std::array<Motion, 6> kMotions{Motion::kZ,     Motion::kTheta, Motion::kX,
                                                Motion::kDelta, Motion::kY,     Motion::kPsi};
/// "z", "theta", "x", "delta", "y", "psi".
std::string_view motion_name(Motion motion);
/// Order of the motion's block: 3, 3, 5, 3, 5, 5.
int motion_order(Motion motion);

struct PredictedBlocks {
  std::array<Eigen::MatrixXd, 6> block;  ///< indexed by Motion
  const Eigen::MatrixXd& operator[](Motion m) const { return block[static_cast<size_t>(m)]; }
};

/// A_z = C3(gamma_z (ki_z, kp_z, kd_z)), A_theta likewise (99b-c; errata E8),
/// A_x = Gamma5(q_x, (f_p,x, k_r), (kp_x, kd_x)), A_delta = Gamma3((f~_p,x, k_r), (kp_x, kd_x)) (87),
/// A_y = Gamma5(q_y, (f_p,y, k_r), (kp_y, kd_y)), A_psi = Gamma5(q_psi, (f_p,psi, k_r), (kp_y, kd_y)) (93).
PredictedBlocks predicted_blocks(const MotionConstants& c, const BaseGains& k);

/// How far an actual block is from its prediction: max |actual - predicted| / max(1, max |predicted|).
double block_mismatch(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& predicted);

}  // namespace barsim
