#include "core/control/gain_design.hpp"

#include <gtest/gtest.h>

#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(GainDesign, ReducesToEqualGainsWhenSymmetric) {
  const VehicleGainsPair g = design_gains(test::symmetric_model(), test::paper_base_gains());
  const BaseGains b = test::paper_base_gains();
  for (const VehicleGains& k : g) {
    EXPECT_NEAR(k.kp_x, b.kp_x, 1e-14);
    EXPECT_NEAR(k.kd_x, b.kd_x, 1e-14);
    EXPECT_NEAR(k.kp_y, b.kp_y, 1e-14);
    EXPECT_NEAR(k.kd_y, b.kd_y, 1e-14);
    EXPECT_NEAR(k.kp_psi, 0.0, 1e-14);  // companion (73): no yaw feedback needed
    EXPECT_NEAR(k.kd_psi, 0.0, 1e-14);
    EXPECT_NEAR(k.kp_z, b.kp_z, 1e-14);
    EXPECT_NEAR(k.kd_z, b.kd_z, 1e-14);
    EXPECT_NEAR(k.ki_z, b.ki_z, 1e-14);
    EXPECT_EQ(k.k_r, b.k_r);
  }
}

TEST(GainDesign, SatisfiesTheDesignRelations) {
  std::mt19937 rng(61);
  const Model model = test::random_asymmetric_model(rng);
  const BaseGains b = test::paper_base_gains();
  const VehicleGainsPair g = design_gains(model, b);
  const MotionConstants c = motion_constants(model);
  // (85a): kp_x^1 - kp_x^2 = f_p,x Delta_x (d1 l1 - d2 l2) / (d1 l1 - d2 l2) = f_p,x Delta_x.
  EXPECT_NEAR(g[0].kp_x - g[1].kp_x, c.f_p_x * c.delta_x, 1e-12);
  EXPECT_NEAR(g[0].kd_x - g[1].kd_x, c.f_p_x / b.k_r * c.delta_x, 1e-12);
  EXPECT_NEAR(g[0].kp_y - g[1].kp_y, c.f_p_y * c.delta_y, 1e-12);
  // (97): equal ratios Delta_z1 / Delta_z2 for p, d and i.
  const double ratio = c.delta_z1 / c.delta_z2;
  EXPECT_NEAR(g[0].kp_z / g[1].kp_z, ratio, 1e-12);
  EXPECT_NEAR(g[0].kd_z / g[1].kd_z, ratio, 1e-12);
  EXPECT_NEAR(g[0].ki_z / g[1].ki_z, ratio, 1e-12);
  // (98): the two vehicles' shares average to the base gain.
  EXPECT_NEAR(g[0].kp_z + g[1].kp_z, 2 * b.kp_z, 1e-12);
  EXPECT_NEAR(g[0].ki_z + g[1].ki_z, 2 * b.ki_z, 1e-12);
}

TEST(GainDesign, InferredBaseGainsRoundTrip) {
  std::mt19937 rng(62);
  const Model model = test::random_asymmetric_model(rng);
  const BaseGains b{0.8, 1.9, 1.3, 2.2, 1.7, 2.9, 0.4, 5.5};
  const InferredBaseGains inferred = infer_base_gains(model, design_gains(model, b));
  EXPECT_LT(inferred.relation_residual, 1e-14);
  EXPECT_NEAR(inferred.base.kp_x, b.kp_x, 1e-14);
  EXPECT_NEAR(inferred.base.kd_y, b.kd_y, 1e-14);
  EXPECT_NEAR(inferred.base.ki_z, b.ki_z, 1e-14);
  EXPECT_EQ(inferred.base.k_r, b.k_r);

  VehicleGainsPair off = design_gains(model, b);
  off[1].kp_psi *= 1.1;
  EXPECT_GT(infer_base_gains(model, off).relation_residual, 1e-3);
}

TEST(GainDesign, SignConditionsPredictTheSignOfEveryDesignedGain) {
  // Remark 24: both kp_x^j > 0 iff kp_x > -f_p,x min_j(d_j l_j Delta_x / (d1 l1 - d2 l2)).
  std::mt19937 rng(63);
  std::uniform_real_distribution<double> gain(-0.3, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const Model model = test::random_asymmetric_model(rng);
    BaseGains b = test::paper_base_gains();
    b.kp_x = gain(rng);
    b.kp_y = gain(rng);
    const VehicleGainsPair g = design_gains(model, b);
    for (const Condition& c : design_conditions(model, b)) {
      if (c.name.rfind("kp_x > -f_p,x", 0) == 0) {
        EXPECT_EQ(c.holds, g[0].kp_x > 0 && g[1].kp_x > 0);
      }
      if (c.name.rfind("kp_y > -f_p,y", 0) == 0) {
        EXPECT_EQ(c.holds, g[0].kp_y > 0 && g[1].kp_y > 0);
      }
      if (c.name.rfind("kd_x > -f_p,x", 0) == 0) {
        EXPECT_EQ(c.holds, g[0].kd_x > 0 && g[1].kd_x > 0);
      }
    }
  }
}

TEST(GainDesign, StabilityConditionsCompareBothSides) {
  const Model model = test::experiment_model();
  BaseGains b = test::paper_base_gains();
  b.k_r = 0.5;  // below kp_x / kd_x = 2/3
  const std::vector<Condition> conditions = design_conditions(model, b);
  const auto find = [&](const std::string& name) {
    return *std::find_if(conditions.begin(), conditions.end(), [&](const Condition& c) { return c.name == name; });
  };
  const Condition attitude = find("k_r > kp_x/kd_x");
  EXPECT_FALSE(attitude.holds);
  EXPECT_DOUBLE_EQ(attitude.lhs, 0.5);
  EXPECT_DOUBLE_EQ(attitude.rhs, 1.0 / 1.5);
  EXPECT_LT(attitude.margin(), 0.0);
  const MotionConstants c = motion_constants(model);
  const Condition integral = find("ki_z < min(gamma_z, gamma_theta) kp_z kd_z");
  EXPECT_TRUE(integral.holds);
  EXPECT_DOUBLE_EQ(integral.rhs, std::min(c.gamma_z, c.gamma_theta) * 2.0 * 2.5);
}

ModelParameters figure10(double m1, double l1, double m2, double l2) {
  ModelParameters p;
  p.bar = {1.0, 0.5};
  p.vehicle[0] = {1, m1, l1, 0.8};
  p.vehicle[1] = {2, m2, l2, -0.8};
  return p;
}

TEST(GainDesign, Figure10GoodAndBadAsymmetry) {
  // Companion Fig. 10: heavier vehicle (2M) on the shorter cable (L) gives
  // Delta_x = 0; on the longer cable Delta_x = m / (2M).
  const double M = 2.0, L = 0.7, m = 1.0;
  const AsymmetryReport good = asymmetry_report(Model(figure10(2 * M, L, M, 2 * L)));
  EXPECT_NEAR(good.delta_x, 0.0, 1e-15);
  EXPECT_EQ(good.reading, "good");
  EXPECT_TRUE(good.heavier_on_shorter);
  const AsymmetryReport bad = asymmetry_report(Model(figure10(2 * M, 2 * L, M, L)));
  EXPECT_NEAR(bad.delta_x, m / (2 * M), 1e-14);
  EXPECT_EQ(bad.reading, "bad");
  EXPECT_FALSE(bad.heavier_on_shorter);
  // Fig. 10: kp_x > (1/8)(g/L)(m/M) for both gains to be positive.
  BaseGains b = test::paper_base_gains();
  const Model bad_model(figure10(2 * M, 2 * L, M, L));
  for (const Condition& c : design_conditions(bad_model, b)) {
    if (c.name.rfind("kp_x > -f_p,x", 0) == 0) {
      EXPECT_NEAR(c.rhs, 9.81 / (8 * L) * m / M, 1e-12);
    }
  }
}

TEST(GainDesign, ExperimentPairingIsGoodAndSwappedIsBad) {
  const AsymmetryReport experiment = asymmetry_report(test::experiment_model());
  EXPECT_EQ(experiment.reading, "good");
  EXPECT_TRUE(experiment.heavier_on_shorter);
  EXPECT_LT(std::abs(experiment.delta_x), std::abs(experiment.delta_x_swapped));
  ModelParameters p = test::experiment_model().parameters();
  std::swap(p.vehicle[0].mass, p.vehicle[1].mass);
  EXPECT_EQ(asymmetry_report(Model(p)).reading, "bad");
  EXPECT_EQ(asymmetry_report(test::symmetric_model()).reading, "good");  // Delta_x = 0
}

}  // namespace
}  // namespace barsim
