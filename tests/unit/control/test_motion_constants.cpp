#include "core/control/motion_constants.hpp"

#include <gtest/gtest.h>

#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(MotionConstants, ReduceToTheSymmetricCase) {
  // Companion eqs. 78-80 for m1 = m2 = M, l1 = l2 = l, d1 = -d2 = d.
  const Model model = test::symmetric_model();
  const double g = model.g(), m = model.m(), J = model.J(), M = 2.5, l = 1.3, d = 1.0;
  const MotionConstants c = motion_constants(model);
  EXPECT_NEAR(c.delta_x, 0.0, 1e-15);
  EXPECT_NEAR(c.delta_y, 0.0, 1e-15);
  EXPECT_NEAR(c.f_p_x, g / l, 1e-14);
  EXPECT_NEAR(c.q_x, m / (2 * M), 1e-14);
  EXPECT_NEAR(c.f_p_delta, g / l * m / (2 * M), 1e-14);
  EXPECT_NEAR(c.f_p_y, g / l, 1e-14);
  EXPECT_NEAR(c.q_y, m / (2 * M), 1e-14);
  EXPECT_NEAR(c.f_p_psi, d * d * m / J * g / l, 1e-13);
  EXPECT_NEAR(c.q_psi, J / (d * d * m) * m / (2 * M), 1e-14);
  EXPECT_NEAR(c.gamma_z, 1.0 / (1.0 + m / (2 * M)), 1e-14);
  EXPECT_NEAR(c.gamma_theta, 1.0 / (1.0 + J * m / (d * d * m * 2 * M)), 1e-14);
  EXPECT_NEAR(c.delta_z1, c.delta_z2, 1e-12);
}

TEST(MotionConstants, GeneralLongitudinalFrequencyDiffersFromThePrintedOne) {
  // errata E6: f_p,x = g (d1 l1 - d2 l2) / ((d1 - d2) l1 l2); the printed
  // g (l1 + l2) / (2 l1 l2) holds only when d1 = -d2 or l1 = l2.
  const Model experiment = test::experiment_model();  // d1 = -d2
  const double l1 = experiment.l(0), l2 = experiment.l(1);
  EXPECT_NEAR(motion_constants(experiment).f_p_x, experiment.g() * (l1 + l2) / (2 * l1 * l2), 1e-14);

  ModelParameters p = experiment.parameters();
  p.vehicle[1].attachment = -0.6;
  const Model offset(p);
  const double printed = offset.g() * (l1 + l2) / (2 * l1 * l2);
  const MotionConstants c = motion_constants(offset);
  EXPECT_GT(std::abs(c.f_p_x - printed), 1e-3);
  EXPECT_DOUBLE_EQ(c.f_p_x, c.f_p_y);  // same expression as companion 93c
}

TEST(MotionConstants, AllPositiveForOppositeAttachments) {
  // Companion Remarks 26 and 27.
  std::mt19937 rng(51);
  for (int trial = 0; trial < 100; ++trial) {
    const MotionConstants c = motion_constants(test::random_asymmetric_model(rng));
    for (double v : {c.f_p_x, c.q_x, c.f_p_delta, c.f_p_y, c.q_y, c.f_p_psi, c.q_psi, c.gamma_z, c.gamma_theta}) {
      EXPECT_GT(v, 0.0);
    }
    EXPECT_LT(c.gamma_theta, 1.0);
  }
}

}  // namespace
}  // namespace barsim
