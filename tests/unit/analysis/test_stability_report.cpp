#include "core/analysis/stability_report.hpp"
#include "core/control/integral_equilibrium.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

StabilityReport report(const Model& model, const BaseGains& b) {
  return analyze_stability(model, test::designed_controllers(model, b), 10.0);
}

TEST(StabilityReport, AttitudeGainFlipsHurwitzAtKpOverKd) {
  // Companion (88): k_r > kp_x/kd_x. Make x the binding motion (kp_y/kd_y smaller).
  const Model model = test::experiment_model();
  BaseGains b = test::paper_base_gains();
  b.kp_x = 2.0;
  b.kd_x = 1.0;
  for (double k_r : {2.0 * (1 + 1e-3), 2.0 * (1 - 1e-3)}) {
    b.k_r = k_r;
    const StabilityReport r = report(model, b);
    EXPECT_EQ(r.hurwitz, k_r > 2.0) << "k_r = " << k_r;
    EXPECT_EQ(r.predicted_hurwitz, r.hurwitz);
    EXPECT_LT(std::abs(r.max_real_part), 1e-2);  // close to the boundary
  }
}

TEST(StabilityReport, AttitudeGainFlipsHurwitzAtKpOverKdLaterally) {
  // Companion (94): k_r > kp_y/kd_y.
  std::mt19937 rng(141);
  const Model model = test::random_asymmetric_model(rng);
  BaseGains b = test::paper_base_gains();
  b.kp_y = 3.0;
  b.kd_y = 1.2;
  for (double k_r : {2.5 * (1 + 1e-3), 2.5 * (1 - 1e-3)}) {
    b.k_r = k_r;
    EXPECT_EQ(report(model, b).hurwitz, k_r > 2.5) << "k_r = " << k_r;
  }
}

TEST(StabilityReport, IntegralGainFlipsHurwitzAtItsBound) {
  // Companion (100): ki_z < min(gamma_z, gamma_theta) kp_z kd_z.
  for (const Model& model : {test::experiment_model(), test::symmetric_model()}) {
    BaseGains b = test::paper_base_gains();
    const MotionConstants c = motion_constants(model);
    const double bound = std::min(c.gamma_z, c.gamma_theta) * b.kp_z * b.kd_z;
    for (double factor : {1 - 1e-3, 1 + 1e-3}) {
      b.ki_z = bound * factor;
      const StabilityReport r = report(model, b);
      EXPECT_EQ(r.hurwitz, factor < 1.0) << "ki_z = " << b.ki_z;
      const auto integral = std::find_if(r.conditions.begin(), r.conditions.end(),
                                         [](const Condition& x) { return x.equation == "companion (100)"; });
      ASSERT_NE(integral, r.conditions.end());
      EXPECT_EQ(integral->holds, factor < 1.0);
      EXPECT_NEAR(integral->rhs, bound, 1e-12);
    }
  }
}

TEST(StabilityReport, IntegralSaturationScalesTheIntegralGain) {
  // Companion Remark 14: the linearisation sees ki_z^j alpha_j. The vehicles
  // miss different accelerations (the bar's share over their own mass), so
  // alpha_1 != alpha_2 and the vertical ratio of eq. 97 breaks ...
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
  for (auto& ci : c) ci.saturation.integral = 4.0;
  const auto alpha = integral_saturation_slopes(model, c);
  EXPECT_LT(alpha[0], alpha[1]);
  EXPECT_GT(analyze_stability(model, c, 10.0).decomposition.F_z.norm(), 1e-3);
  // ... unless the design compensates: ki_z^j / alpha_j.
  compensate_integral_saturation(model, c);
  const StabilityReport r = analyze_stability(model, c, 10.0);
  EXPECT_NEAR(r.base.ki_z, test::paper_base_gains().ki_z, 1e-12);
  EXPECT_LT(r.max_eigenvalue_mismatch, 1e-8);
  EXPECT_LT(r.decomposition.F_z.norm(), 1e-9);
  EXPECT_LT(r.design_relation_residual, 1e-12);
}

TEST(StabilityReport, ReportsTheAsymmetryAndTheFiniteDifferenceCheck) {
  const StabilityReport r = report(test::experiment_model(), test::paper_base_gains());
  EXPECT_EQ(r.asymmetry.reading, "good");
  EXPECT_LT(r.finite_difference_check, 1e-6);
  EXPECT_EQ(r.jacobian_eigenvalues.size(), 32u);
  EXPECT_EQ(r.predicted_eigenvalues.size(), 32u);
  EXPECT_LT(r.design_relation_residual, 1e-14);
  EXPECT_TRUE(r.hurwitz);
  EXPECT_LT(r.max_real_part, 0.0);
}

TEST(StabilityReport, InputBoundConditionAppearsWithFullSaturation) {
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
  for (auto& ci : c) {
    ci.saturation = SaturationLimits{0.5, 0.5, 0.5, 0.5, 0.3, 0.3, 0.5, 5.0};
  }
  const StabilityReport r = analyze_stability(model, c, 10.0);
  int bounds = 0;
  for (const Condition& x : r.conditions) {
    if (x.kind == "bound") {
      ++bounds;
      EXPECT_TRUE(x.holds);
      EXPECT_LT(x.lhs, x.rhs);
    }
  }
  EXPECT_EQ(bounds, 2);
}

TEST(EquilibriumStability, AtThePapersCaseItIsTheReportsJacobian) {
  // theta* = 0, F* = 0 anywhere (any p*, yaw): the same eigenvalues as the
  // canonical analysis (companion Remark 13), to round-off.
  std::mt19937 rng(151);
  const Model model = test::random_asymmetric_model(rng);
  const auto c = test::designed_controllers(model, test::paper_base_gains());
  const StabilityReport r = analyze_stability(model, c, 10.0);
  const EquilibriumStability e =
      analyze_equilibrium(model, c, PoseSetpoint{Vector3(0.3, -2.0, 1.5), 0.8, 0.0, 0.0}, 10.0);
  ASSERT_EQ(e.jacobian_eigenvalues.size(), r.jacobian_eigenvalues.size());
  EXPECT_LT(max_matched_difference(e.jacobian_eigenvalues, r.jacobian_eigenvalues), 1e-9);
  EXPECT_EQ(e.hurwitz, r.hurwitz);
  EXPECT_NEAR(e.max_real_part, r.max_real_part, 1e-9);
}

TEST(EquilibriumStability, AnyPitchAndNormalForceIsATrueEquilibriumOfTheClosedLoop) {
  std::mt19937 rng(152);
  for (int trial = 0; trial < 8; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.5 * model.m());
    const PoseSetpoint sp = test::random_attainable_setpoint(model, rng);
    const EquilibriumStability e = analyze_equilibrium(model, c, sp, 10.0);
    EXPECT_LT(e.equilibrium_residual, 1e-10) << "trial " << trial;
    EXPECT_LT(e.finite_difference_check, 1e-6) << "trial " << trial;
    EXPECT_EQ(e.jacobian_eigenvalues.size(), 32u);
    for (int i = 0; i < kVehicles; ++i) EXPECT_GT(e.tension[i], 0.0);
  }
}

TEST(EquilibriumStability, AFullyActuatedVehicleIsTheLimitOfAnInfiniteAttitudeGain) {
  // k_r -> infinity: the 26 states left (no r_j) carry the eigenvalues that
  // stay finite; the under-actuated loop's other 6 go to -k_r and -lambda.
  const Model model = test::experiment_model();
  const PoseSetpoint sp{Vector3::Zero(), 0.0, 20.0 * M_PI / 180.0, 4.0};
  const auto ideal = barsim::designed_controllers(model, test::paper_base_gains(), SaturationLimits{}, 0.0,
                                                  {model.m_vehicle(0), model.m_vehicle(1)}, {true, true});
  const EquilibriumStability full = analyze_equilibrium(model, ideal, sp, 10.0);
  ASSERT_EQ(full.jacobian_eigenvalues.size(), 26u);
  EXPECT_LT(full.equilibrium_residual, 1e-10);
  BaseGains fast = test::paper_base_gains();
  fast.k_r = 1e6;
  const EquilibriumStability under = analyze_equilibrium(model, test::designed_controllers(model, fast), sp, 10.0);
  ASSERT_EQ(under.jacobian_eigenvalues.size(), 32u);
  EigenvalueList slow;
  int lambdas = 0;
  for (const auto& v : under.jacobian_eigenvalues) {
    if (v.real() < -1e5) continue;                             // the attitude loops, about -k_r
    if (std::abs(v + 10.0) < 1e-6 && ++lambdas > 6) continue;  // r_j'r_j = 1: two of the eight -lambda
    slow.push_back(v);
  }
  ASSERT_EQ(slow.size(), 26u);
  EXPECT_LT(max_matched_difference(full.jacobian_eigenvalues, slow), 1e-4);
  EXPECT_FALSE(analyze_stability(model, ideal, 10.0).theorem_blocks);
}

TEST(EquilibriumStability, AVehicleWithoutIntegralActionLeavesItsIntegratorOut) {
  const Model model = test::experiment_model();
  BaseGains b = test::paper_base_gains();
  b.ki_z = 0.0;
  const auto c = test::designed_controllers(model, b, model.m());  // the bar's mass known: no integral needed
  const EquilibriumStability e = analyze_equilibrium(model, c, PoseSetpoint{}, 10.0);
  EXPECT_EQ(e.jacobian_eigenvalues.size(), 30u);
  EXPECT_TRUE(e.hurwitz) << "a PD loop: xi_j, read by nothing, would only add eigenvalues at 0";
  const StabilityReport r = analyze_stability(model, c, 10.0);
  EXPECT_FALSE(r.theorem_blocks);
  for (const Condition& k : r.conditions) EXPECT_EQ(k.name.find("ki_z"), std::string::npos) << k.name;
}

TEST(EquilibriumStability, RefusesASetpointTheCablesCannotHold) {
  const Model model = test::experiment_model();
  const auto c = test::designed_controllers(model, test::paper_base_gains());
  const PoseSetpoint pushing{Vector3::Zero(), 0.0, 0.5, -3.0 * model.m() * model.g()};
  EXPECT_THROW(analyze_equilibrium(model, c, pushing, 10.0), std::invalid_argument);
}

}  // namespace
}  // namespace barsim
