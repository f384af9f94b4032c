// The paper's theorem, checked numerically (companion eqs. 82-99 with the
// corrections of docs/errata.md): with the designed gains the projected Jacobian
// is similar to the predicted block-triangular form.
#include "core/analysis/decomposition.hpp"
#include "core/control/integral_equilibrium.hpp"

#include <gtest/gtest.h>

#include "core/analysis/stability_report.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

constexpr double kLambda = 10.0;

void expect_theorem_holds(const Model& model, const BaseGains& base, const std::string& label) {
  const StabilityReport r = analyze_stability(model, test::designed_controllers(model, base), kLambda);
  SCOPED_TRACE(label);
  EXPECT_LT(r.max_eigenvalue_mismatch, 1e-8);
  EXPECT_LT(r.decomposition.F_x.norm(), 1e-9);
  EXPECT_LT(r.decomposition.F_y.norm(), 1e-9);
  EXPECT_LT(r.decomposition.F_z.norm(), 1e-9);
  EXPECT_LT(r.decomposition.structural_residual, 1e-9);
  EXPECT_LT(r.decomposition.constraint_block_residual, 1e-9);
  EXPECT_LT(r.max_block_mismatch, 1e-9);
  EXPECT_EQ(r.hurwitz, r.predicted_hurwitz);
}

TEST(Decomposition, TheoremHoldsForTheSymmetricSystem) {
  expect_theorem_holds(test::symmetric_model(), test::paper_base_gains(), "symmetric");
}

TEST(Decomposition, TheoremHoldsForTheExperiment) {
  expect_theorem_holds(test::experiment_model(), test::paper_base_gains(), "experiment");
}

TEST(Decomposition, TheoremHoldsForRandomAsymmetricSystems) {
  std::mt19937 rng(121);
  std::uniform_real_distribution<double> gain(0.3, 3.0);
  for (int trial = 0; trial < 25; ++trial) {
    const Model model = test::random_asymmetric_model(rng);
    ASSERT_NE(model.d(0), -model.d(1));
    ASSERT_NE(model.l(0), model.l(1));
    ASSERT_NE(model.m_vehicle(0), model.m_vehicle(1));
    BaseGains b{gain(rng), gain(rng), gain(rng), gain(rng), gain(rng), gain(rng), 0.0, 0.0};
    b.ki_z = 0.5 * gain(rng) * b.kp_z * b.kd_z * 0.3;
    b.k_r = gain(rng) * 3.0;
    expect_theorem_holds(model, b, "random trial " + std::to_string(trial));
  }
}

TEST(Decomposition, BlocksAreTheKrylovCoordinatesOfRemark3) {
  // The rows of P_x are e1' A^k: P_x z = (x, x', x'', ...).
  const Model model = test::experiment_model();
  const auto c = test::designed_controllers(model, test::paper_base_gains());
  const StabilityReport r = analyze_stability(model, c, kLambda);
  const Decomposition& d = r.decomposition;
  const int x = motion_offset(Motion::kX);
  EXPECT_EQ(d.P(x, state_index::kP), 1.0);
  EXPECT_EQ(d.P.row(x).cwiseAbs().sum(), 1.0);
  EXPECT_EQ(motion_offset(Motion::kZ), 0);
  EXPECT_EQ(motion_offset(Motion::kTheta), 3);
  EXPECT_EQ(motion_offset(Motion::kDelta), 11);
  EXPECT_EQ(motion_offset(Motion::kPsi), 19);
  // The constraint rows are f'(z*).
  EXPECT_EQ(d.P.bottomRows<8>().cwiseAbs().maxCoeff() > 0.0, true);
}

/// The printed law (paper eq. 12): the yaw term with the opposite sign, which
/// is the errata E5 law with kp_psi, kd_psi negated.
std::array<ControllerParameters, kVehicles> printed_yaw_sign(std::array<ControllerParameters, kVehicles> c) {
  for (ControllerParameters& ci : c) {
    ci.gains.kp_psi = -ci.gains.kp_psi;
    ci.gains.kd_psi = -ci.gains.kd_psi;
  }
  return c;
}

TEST(Decomposition, PrintedYawSignBreaksTheLateralDecoupling) {
  // Why errata E5 is needed: with the printed sign F_y does not vanish, the
  // Jacobian's eigenvalues are not the predicted ones, and for some
  // asymmetric parameters the closed loop is unstable although every
  // predicted block is Hurwitz.
  const Model model = test::experiment_model();
  const auto printed = printed_yaw_sign(test::designed_controllers(model, test::paper_base_gains()));
  const StabilityReport r = analyze_stability(model, printed, kLambda);
  EXPECT_GT(r.decomposition.F_y.norm(), 1e-2);
  EXPECT_GT(r.max_eigenvalue_mismatch, 1e-3);
  EXPECT_LT(r.decomposition.F_x.norm(), 1e-9);  // the longitudinal and vertical motions do not see the yaw term
  EXPECT_LT(r.decomposition.F_z.norm(), 1e-9);

  std::mt19937 rng(122);
  int unstable_but_predicted_stable = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Model m = test::random_asymmetric_model(rng);
    const auto c = test::designed_controllers(m, test::paper_base_gains());
    const StabilityReport corrected = analyze_stability(m, c, kLambda);
    const StabilityReport as_printed = analyze_stability(m, printed_yaw_sign(c), kLambda);
    ASSERT_TRUE(corrected.hurwitz);
    if (as_printed.predicted_hurwitz && !as_printed.hurwitz) ++unstable_but_predicted_stable;
  }
  EXPECT_GT(unstable_but_predicted_stable, 0);
}

TEST(Decomposition, GainsThatBreakTheDesignRelationsCouple) {
  // Equal gains on an asymmetric system: F_x no longer vanishes.
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains());
  c[1].gains = c[0].gains;
  const StabilityReport r = analyze_stability(model, c, kLambda);
  EXPECT_GT(r.design_relation_residual, 1e-3);
  EXPECT_GT(r.decomposition.F_x.norm(), 1e-3);
  EXPECT_GT(r.decomposition.F_z.norm(), 1e-6);
}

}  // namespace
}  // namespace barsim
