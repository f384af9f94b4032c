#include "core/analysis/predicted_blocks.hpp"

#include <gtest/gtest.h>

#include "core/analysis/routh.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(PredictedBlocks, HaveTheMotionOrders) {
  const PredictedBlocks b = predicted_blocks(motion_constants(test::experiment_model()), test::paper_base_gains());
  int total = 0;
  for (Motion m : kMotions) {
    EXPECT_EQ(b[m].rows(), motion_order(m)) << motion_name(m);
    EXPECT_EQ(b[m].cols(), motion_order(m));
    total += motion_order(m);
  }
  EXPECT_EQ(total, 24);  // 32 states minus 8 constraints
}

TEST(PredictedBlocks, SymmetricSystemIsTheCraneOfRemark20) {
  // Companion eq. 78a: A_x = Gamma5(m/(2M), (g/l, k_r), (kp_x, kd_x)).
  const Model model = test::symmetric_model();
  const BaseGains k = test::paper_base_gains();
  const PredictedBlocks b = predicted_blocks(motion_constants(model), k);
  const Eigen::MatrixXd crane = gamma5(model.m() / (2 * 2.5), model.g() / 1.3, k.k_r, k.kp_x, k.kd_x);
  EXPECT_LT((b[Motion::kX] - crane).cwiseAbs().maxCoeff(), 1e-13);
  // Eq. 80a: A_z = C3(gamma_z (ki, kp, kd)) with gamma_z = (1 + m/(2M))^-1.
  const double gamma_z = 1.0 / (1.0 + model.m() / 5.0);
  const Eigen::VectorXd a = controllable_form_coefficients(b[Motion::kZ]);
  EXPECT_NEAR(a(0), gamma_z * k.ki_z, 1e-14);
  EXPECT_NEAR(a(1), gamma_z * k.kp_z, 1e-14);
  EXPECT_NEAR(a(2), gamma_z * k.kd_z, 1e-14);
}

TEST(PredictedBlocks, NamesAndOffsetsFollowPaperEq22) {
  EXPECT_EQ(motion_name(Motion::kZ), "z");
  EXPECT_EQ(motion_name(Motion::kPsi), "psi");
  EXPECT_EQ(motion_order(Motion::kDelta), 3);
  EXPECT_EQ(motion_order(Motion::kY), 5);
}

}  // namespace
}  // namespace barsim
