// Unit tests for core/control/controller_design: the controllers of a
// design (designed or explicit gains), the input bound of companion eqs.
// 49-50, and what the feedforward misses (companion eq. 51).
#include "core/control/controller_design.hpp"

#include <gtest/gtest.h>

#include "core/control/integral_equilibrium.hpp"
#include "core/control/saturation.hpp"
#include "core/model/equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

/// Every channel saturated at sigma.
SaturationLimits limits(double sigma) {
  SaturationLimits s;
  for (const SaturationChannel& c : kSaturationChannels) s.*c.member = sigma;
  return s;
}

TEST(ControllerDesign, DesignedModeIsTheDesignedControllers) {
  const Model model = test::experiment_model();
  ControllerDesign d;
  d.base = test::paper_base_gains();
  d.saturation = limits(3.0);
  d.bar_mass_estimate = 0.5;
  d.vehicle_mass_estimates = {2.0, 3.6};
  d.fully_actuated = {false, true};
  const auto c = controllers_of(model, d);
  const auto expected = designed_controllers(model, d.base, d.saturation, 0.5, {2.0, 3.6}, {false, true});
  for (size_t j = 0; j < kVehicles; ++j) {
    EXPECT_EQ(c[j].gains.kp_x, expected[j].gains.kp_x);
    EXPECT_EQ(c[j].gains.ki_z, expected[j].gains.ki_z) << "ki_z compensated for the integral saturation";
    EXPECT_EQ(c[j].gains.k_r, expected[j].gains.k_r);
    EXPECT_EQ(c[j].vehicle_mass_estimate, d.vehicle_mass_estimates[j]);
  }
  EXPECT_EQ(c[1].gains.k_r, kIdealAttitudeGain);
}

TEST(ControllerDesign, ExplicitModeKeepsEachVehiclesGains) {
  const Model model = test::experiment_model();
  ControllerDesign d;
  d.mode = GainMode::kExplicit;
  d.gains[0].kp_x = 1.25;
  d.gains[1].kp_x = -0.5;
  d.gains[1].ki_z = 0.75;
  d.saturation = limits(2.0);
  d.bar_mass_estimate = 1.0;
  d.vehicle_mass_estimates = {2.5, 3.0};
  const auto c = controllers_of(model, d);
  EXPECT_EQ(c[0].gains.kp_x, 1.25);
  EXPECT_EQ(c[1].gains.kp_x, -0.5);
  EXPECT_EQ(c[1].gains.ki_z, 0.75) << "explicit gains are not compensated";
  EXPECT_EQ(c[1].saturation.integral, 2.0);
  EXPECT_EQ(c[0].bar_mass_estimate, 1.0);
  EXPECT_EQ(c[1].vehicle_mass_estimate, 3.0);
}

TEST(ControllerDesign, InputBoundExcessNamesTheVehicleAndBothSides) {
  const Model model = test::experiment_model();
  ControllerDesign d;
  d.base = test::paper_base_gains();
  d.vehicle_mass_estimates = {model.m_vehicle(0), model.m_vehicle(1)};
  EXPECT_FALSE(input_bound_excess(model, controllers_of(model, d))) << "unsaturated: eq. 50 bounds nothing";
  d.saturation = limits(0.1);
  EXPECT_FALSE(input_bound_excess(model, controllers_of(model, d))) << "small limits keep the thrust";
  d.saturation = limits(50.0);
  const auto c = controllers_of(model, d);
  const std::optional<InputBoundExcess> e = input_bound_excess(model, c);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->vehicle, 0) << "the first vehicle whose bound is too large";
  EXPECT_EQ(e->bound, input_bound(model.m_vehicle(0), model.d(0), c[0].gains, c[0].saturation));
  EXPECT_EQ(e->feedforward, hover_input(model, 0, 0.0, model.m_vehicle(0)).norm());
  EXPECT_GE(e->bound, e->feedforward);
}

TEST(IntegralEquilibrium, MissingAccelerationIsTheFeedforwardsShortfall) {
  const Model model = test::experiment_model();
  for (int j = 0; j < kVehicles; ++j) {
    EXPECT_EQ(missing_acceleration(model, j, model.m(), model.m_vehicle(j)), 0.0) << "true masses: nothing missing";
    // (m_hat - m) d_i/(d_i - d_j) g / m_j: the bar's share of vehicle j (eq. 24) as the estimate misses it.
    const double share = model.d(1 - j) / (model.d(1 - j) - model.d(j));
    EXPECT_NEAR(missing_acceleration(model, j, 0.5, model.m_vehicle(j)),
                (0.5 - model.m()) * share * model.g() / model.m_vehicle(j), 1e-14);
  }
}

}  // namespace
}  // namespace barsim
