// Companion Sections VI-E (pitch) and VI-F (normal force): the blocks of
// eqs. 103 and 106 against P A P^-1 of the actual closed loop.
#include <gtest/gtest.h>

#include <cmath>

#include "core/analysis/companion_sections.hpp"
#include "core/analysis/eigenvalue_matching.hpp"
#include "core/analysis/stability_report.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

constexpr double kLambda = 10.0;

PoseSetpoint pitched(double degrees) {
  PoseSetpoint sp;
  sp.pitch = degrees * M_PI / 180.0;
  return sp;
}

PoseSetpoint tensioned(const Model& model, double r) {
  PoseSetpoint sp;
  sp.normal_force = r * model.m() * model.g() / 2.0;  // companion eq. 104
  return sp;
}

std::array<ControllerParameters, kVehicles> ideal_pd(const Model& model) {
  return test::ideal_pd_controllers(model, test::paper_base_gains());
}

double leading_order_mismatch(const Model& model, double r) {
  return compare_with_companion_section(model, ideal_pd(model), tensioned(model, r), kLambda)
      .max_leading_order_mismatch;
}

TEST(CompanionSections, PitchBlocksOfEq103MatchTheJacobianAtEveryPitch) {
  const Model model = test::symmetric_model();
  for (double degrees : {-75.0, -40.0, -10.0, 0.0, 5.0, 30.0, 60.0, 80.0}) {
    const SectionComparison c = compare_with_companion_section(model, ideal_pd(model), pitched(degrees), kLambda);
    EXPECT_EQ(c.section, "VI-E");
    ASSERT_EQ(c.blocks.size(), 5u);
    EXPECT_EQ(c.blocks[1].name, "theta-delta");
    EXPECT_LT(c.max_exact_mismatch, 1e-9) << degrees << " deg";
    EXPECT_LT(c.structural_residual, 1e-9) << degrees << " deg";
    EXPECT_LT(c.constraint_block_residual, 1e-9) << degrees << " deg";
    EXPECT_EQ(c.max_leading_order_mismatch, 0.0);
  }
}

TEST(CompanionSections, PitchCouplesThetaAndDeltaOnlyAwayFromZero) {
  const Model model = test::symmetric_model();
  const auto coupling = [&](double degrees) {
    const Eigen::MatrixXd& b =
        compare_with_companion_section(model, ideal_pd(model), pitched(degrees), kLambda).blocks[1].actual;  // 103f
    return std::abs(b(1, 2)) + std::abs(b(3, 0));
  };
  EXPECT_LT(coupling(0.0), 1e-12);
  EXPECT_GT(coupling(30.0), 0.1);
}

TEST(CompanionSections, LateralBlocksOfEq106AreExactAtEveryNormalForce) {
  const Model model = test::symmetric_model();
  for (double r : {-0.6, -0.2, 0.3, 1.0, 2.5}) {
    const SectionComparison c = compare_with_companion_section(model, ideal_pd(model), tensioned(model, r), kLambda);
    EXPECT_EQ(c.section, "VI-F");
    ASSERT_EQ(c.blocks.size(), 4u);
    EXPECT_EQ(c.blocks[2].name, "y");
    EXPECT_TRUE(c.blocks[2].exact && c.blocks[3].exact);
    EXPECT_LT(c.max_exact_mismatch, 1e-9) << "r = " << r;  // 106d, 106e
    EXPECT_LT(c.structural_residual, 1e-9) << "r = " << r;
    EXPECT_LT(c.constraint_block_residual, 1e-9) << "r = " << r;
  }
}

TEST(CompanionSections, LeadingOrderBlocksOfEq106ErrIn_r_Linearly) {
  const Model model = test::symmetric_model();
  EXPECT_LT(leading_order_mismatch(model, 0.0), 1e-9);
  for (double r : {0.02, -0.02}) {
    const double e = leading_order_mismatch(model, r), e_half = leading_order_mismatch(model, r / 2.0);
    EXPECT_GT(e, 1e-4) << "the O(|r|) blocks are not exact (106b, 106c)";
    EXPECT_NEAR(e_half / e, 0.5, 0.05) << "r = " << r;
    EXPECT_NEAR(leading_order_mismatch(model, r / 20.0) / e, 0.05, 0.01) << "r = " << r;
  }
}

TEST(CompanionSections, BlocksAndConstraintsCarryEveryEigenvalueOfTheLoop) {
  const Model model = test::symmetric_model();
  const auto c = ideal_pd(model);
  const PoseSetpoint sp = pitched(40.0);
  const SectionComparison s = compare_with_companion_section(model, c, sp, kLambda);
  EigenvalueList predicted(6, std::complex<double>(-kLambda, 0.0));
  for (const BlockComparison& b : s.blocks) {
    const EigenvalueList e = sorted_eigenvalues(b.predicted);
    predicted.insert(predicted.end(), e.begin(), e.end());
  }
  const EquilibriumStability at = analyze_equilibrium(model, c, sp, kLambda);
  ASSERT_EQ(at.jacobian_eigenvalues.size(), 24u);  // no r_j, no xi_j in the loop
  EXPECT_LT(max_matched_difference(at.jacobian_eigenvalues, predicted), 1e-6);
  EXPECT_TRUE(at.hurwitz);
}

TEST(CompanionSections, SaysWhyTheyDoNotApply) {
  const Model symmetric = test::symmetric_model();
  const auto ideal = ideal_pd(symmetric);
  PoseSetpoint both = pitched(10.0);
  both.normal_force = 5.0;
  EXPECT_NE(companion_section_problem(symmetric, ideal, both)->find("left for future research"), std::string::npos);
  EXPECT_NE(companion_section_problem(symmetric, test::designed_controllers(symmetric, test::paper_base_gains()),
                                      pitched(10.0))
                ->find("vehicle 1 is under-actuated"),
            std::string::npos);
  auto integral = ideal;
  integral[1].gains.ki_z = 0.3;
  EXPECT_NE(companion_section_problem(symmetric, integral, pitched(10.0))->find("vehicle 2 has integral action"),
            std::string::npos);
  const Model experiment = test::experiment_model();
  EXPECT_NE(companion_section_problem(experiment, ideal_pd(experiment), pitched(10.0))->find("symmetric"),
            std::string::npos);
  EXPECT_THROW(compare_with_companion_section(experiment, ideal_pd(experiment), pitched(10.0), kLambda),
               std::invalid_argument);
  EXPECT_FALSE(companion_section_problem(symmetric, ideal, pitched(10.0)));
}

}  // namespace
}  // namespace barsim
