// Unit tests for the [control] table of a scenario file: designed and
// explicit gains, mass estimates, saturation and fully actuated vehicles.
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

// ---------------------------------------------------------------- gains

TEST(ParseScenario, DesignedGainsEqualDesignGains) {
  const Scenario s = parse(minimal());
  const VehicleGainsPair expected = design_gains(s.model, s.control.base);
  expect_gains_eq(s.control.vehicles[0].gains, expected[0]);
  expect_gains_eq(s.control.vehicles[1].gains, expected[1]);
  // The asymmetric system really has different gains per vehicle.
  EXPECT_NE(s.control.vehicles[0].gains.kp_x, s.control.vehicles[1].gains.kp_x);
  EXPECT_EQ(s.control.vehicles[0].gains.k_r, 4.0);
  EXPECT_EQ(s.control.vehicles[1].gains.k_r, 4.0);
}

TEST(ParseScenario, DesignedModeIsTheDefaultAndCanBeNamed) {
  const Scenario a = parse(minimal());
  const Scenario b = parse(replace(minimal(), "[control]\n", "[control]\ngains = \"designed\"\n"));
  EXPECT_EQ(b.control.mode, GainMode::kDesigned);
  for (int i = 0; i < kVehicles; ++i) expect_gains_eq(a.control.vehicles[i].gains, b.control.vehicles[i].gains);
}

TEST(ParseScenario, DesignedModeReadsMassEstimates) {
  const Scenario s = parse(minimal() + "[[control.vehicle]]\nid = 2\nmass_estimate = 3.25\n");
  EXPECT_EQ(s.control.vehicles[0].vehicle_mass_estimate, 2.22);
  EXPECT_EQ(s.control.vehicles[1].vehicle_mass_estimate, 3.25);
}

TEST(ParseScenario, DesignedModeRejectsPerVehicleGains) {
  const std::string text = minimal() + "[[control.vehicle]]\nid = 1\nkd_psi = 2.0\n";
  const std::string message = error_of(text);
  EXPECT_THAT(message, HasSubstr(at(text, "kd_psi")));
  EXPECT_THAT(message, HasSubstr("control.vehicle[0].kd_psi"));
  EXPECT_THAT(message, HasSubstr("per-vehicle gains need [control] gains = \"explicit\""));
}

TEST(ParseScenario, SaturationChannels) {
  const Scenario s = parse(minimal() +
                           "[control.saturation]\nposition_x = 0.5\nvelocity_x = 0.6\n"
                           "position_y = 0.7\nvelocity_y = 0.8\nposition_z = 0.9\n"
                           "velocity_z = 1.0\nyaw_rate = 1.1\nintegral = 3.0\n");
  for (int i = 0; i < kVehicles; ++i) {
    const SaturationLimits& l = s.control.vehicles[i].saturation;
    EXPECT_EQ(l.position_x, 0.5);
    EXPECT_EQ(l.velocity_x, 0.6);
    EXPECT_EQ(l.position_y, 0.7);
    EXPECT_EQ(l.velocity_y, 0.8);
    EXPECT_EQ(l.position_z, 0.9);
    EXPECT_EQ(l.velocity_z, 1.0);
    EXPECT_EQ(l.yaw_rate, 1.1);
    EXPECT_EQ(l.integral, 3.0);
  }
  // Absent channels are not saturated.
  const Scenario partial = parse(minimal() + "[control.saturation]\nvelocity_z = 2.0\n");
  const SaturationLimits& l = partial.control.vehicles[0].saturation;
  EXPECT_EQ(l.velocity_z, 2.0);
  EXPECT_TRUE(std::isinf(l.position_x));
  EXPECT_TRUE(std::isinf(l.yaw_rate));
  EXPECT_TRUE(std::isinf(l.integral));
  expect_unsaturated(parse(minimal() + "[control.saturation]\n").control.vehicles[1].saturation);
}

TEST(ParseScenario, SaturatedIntegralGainIsCompensatedInDesignedMode) {
  // Designed mode divides each ki_z by the slope alpha_j of the integral
  // saturation at the equilibrium (companion Remark 14), so ki_z alpha_j is
  // the designed gain; the other gains are the designed ones.
  const Scenario s = parse(minimal() + "[control.saturation]\nintegral = 3.0\n");
  const VehicleGainsPair designed = design_gains(s.model, s.control.base);
  const std::array<double, kVehicles> alpha = integral_saturation_slopes(s.model, s.control.vehicles);
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_GT(alpha[i], 0.0);
    EXPECT_LT(alpha[i], 1.0);
    EXPECT_NEAR(s.control.vehicles[i].gains.ki_z * alpha[i], designed[i].ki_z, 1e-12);
    EXPECT_EQ(s.control.vehicles[i].gains.kp_z, designed[i].kp_z);
    EXPECT_EQ(s.control.vehicles[i].gains.kp_x, designed[i].kp_x);
    EXPECT_EQ(s.control.vehicles[i].gains.kd_psi, designed[i].kd_psi);
  }
}

TEST(ParseScenario, IntegralSaturationMustCarryTheMissingWeight) {
  // minimal(): m_hat = 0.5 kg of a 1.48 kg bar; vehicle 1 (2.22 kg) carries half
  // of it, so its feedforward misses 0.98 * 0.5 * 9.81 / 2.22 m/s^2.
  const double missing = 0.98 * 0.5 * 9.81 / 2.22;
  const std::string text = minimal() + "[control.saturation]\nintegral = 1.2\n";
  const std::string message = error_of(text);
  EXPECT_THAT(message,
              HasSubstr(at(text, "[control.saturation]") + "control.saturation: integral = 1.2 m/s^2 "
                                                           "cannot carry what vehicle 1's feedforward misses ("));
  EXPECT_NEAR(missing, 2.16527, 1e-5);
  EXPECT_THAT(message, HasSubstr("(2.16527"));
  EXPECT_THAT(message, HasSubstr("expected integral > 2.16527"));
  EXPECT_NO_THROW(parse(minimal() + "[control.saturation]\nintegral = " + std::to_string(missing * 1.01) + "\n"));
  // With the bar's mass known exactly nothing is missing.
  EXPECT_NO_THROW(parse(replace(minimal(), "bar_mass_estimate = 0.5", "bar_mass_estimate = 1.48") +
                        "[control.saturation]\nintegral = 0.01\n"));
}

TEST(ParseScenario, SaturationLimitsMustKeepTheInputAwayFromZero) {
  // Companion eqs. 49-50: with every channel saturated the input deviates from
  // the feedforward by at most u_bar_j; it must stay below |u_hat_j|.
  const auto limits = [](const std::string& v, const std::string& integral) {
    return "[control.saturation]\nposition_x = " + v + "\nvelocity_x = " + v + "\nposition_y = " + v +
           "\nvelocity_y = " + v + "\nposition_z = " + v + "\nvelocity_z = " + v + "\nyaw_rate = " + v +
           "\nintegral = " + integral + "\n";
  };
  const std::string small = minimal() + limits("0.2", "3.0");
  const Scenario s = parse(small);
  for (int j = 0; j < kVehicles; ++j) {
    const ControllerParameters& c = s.control.vehicles[static_cast<size_t>(j)];
    EXPECT_LT(input_bound(s.model.m_vehicle(j), s.model.d(j), c.gains, c.saturation),
              hover_input(s.model, j, c.bar_mass_estimate, c.vehicle_mass_estimate).norm());
  }
  const std::string large = minimal() + limits("20.0", "30.0");
  const std::string message = error_of(large);
  EXPECT_THAT(message, HasSubstr(at(large, "[control.saturation]") + "control.saturation: the limits let vehicle 1's "
                                                                     "input deviate by up to "));
  EXPECT_THAT(message, HasSubstr("so its thrust could vanish: expected the bound of companion eqs. 49-50 below"));
  // With a channel unbounded eq. 50 gives no bound: nothing to check.
  EXPECT_NO_THROW(parse(minimal() + "[control.saturation]\nposition_x = 20.0\n"));
}

TEST(ParseScenario, SaturationMustBePositiveAndFinite) {
  const std::pair<const char*, const char*> values[] = {{"0", "0"}, {"-1.5", "-1.5"}, {"inf", "inf"}, {"nan", "nan"}};
  for (const auto& [value, rendered] : values) {
    const std::string text = minimal() + "[control.saturation]\nyaw_rate = " + value + "\n";
    const std::string message = error_of(text);
    EXPECT_THAT(message, HasSubstr(at(text, "yaw_rate") + "control.saturation.yaw_rate = " + rendered +
                                   " is invalid: expected a finite number > 0"));
  }
}

TEST(ParseScenario, ExplicitModeReadsPerVehicleGains) {
  const Scenario s =
      parse(world() + "[control]\ngains = \"explicit\"\nbar_mass_estimate = 1.0\n\n" + kExplicitVehicles);
  EXPECT_EQ(s.control.mode, GainMode::kExplicit);
  const VehicleGains& k1 = s.control.vehicles[0].gains;
  EXPECT_EQ(k1.kp_x, 1.0);
  EXPECT_EQ(k1.kd_x, 2.0);
  EXPECT_EQ(k1.kp_y, 1.1);
  EXPECT_EQ(k1.kd_y, 2.1);
  EXPECT_EQ(k1.kp_psi, 0.1);
  EXPECT_EQ(k1.kd_psi, 0.2);
  EXPECT_EQ(k1.kp_z, 2.0);
  EXPECT_EQ(k1.kd_z, 3.0);
  EXPECT_EQ(k1.ki_z, 0.5);
  EXPECT_EQ(k1.k_r, 4.0);
  const VehicleGains& k2 = s.control.vehicles[1].gains;
  EXPECT_EQ(k2.kp_x, 1.5);
  EXPECT_EQ(k2.kd_x, 2.5);
  EXPECT_EQ(k2.kp_y, 1.6);
  EXPECT_EQ(k2.kd_y, 2.6);
  EXPECT_EQ(k2.kp_psi, -0.3);
  EXPECT_EQ(k2.kd_psi, -0.4);
  EXPECT_EQ(k2.kp_z, 2.5);
  EXPECT_EQ(k2.kd_z, 3.5);
  EXPECT_EQ(k2.ki_z, 0.6);
  EXPECT_EQ(k2.k_r, 5.0);
  EXPECT_EQ(s.control.vehicles[0].vehicle_mass_estimate, 2.22);
  EXPECT_EQ(s.control.vehicles[1].vehicle_mass_estimate, 3.0);
  EXPECT_EQ(s.control.vehicles[0].bar_mass_estimate, 1.0);
  EXPECT_EQ(s.control.vehicles[1].bar_mass_estimate, 1.0);
}

TEST(ParseScenario, ExplicitModeRejectsBaseGains) {
  for (const char* key : {"kp_x", "kd_x", "kp_y", "kd_y", "kp_z", "kd_z", "ki_z", "k_r"}) {
    const std::string text = world() + "[control]\ngains = \"explicit\"\n" + key + " = 1.0\n\n" + kExplicitVehicles;
    const std::string message = error_of(text);
    EXPECT_THAT(message, HasSubstr(at(text, std::string(key) + " = 1.0") + "control." + key +
                                   ": base gains are "
                                   "not used with gains = \"explicit\"; give each vehicle's gains in "
                                   "[[control.vehicle]] instead"));
  }
}

TEST(ParseScenario, ExplicitModeNeedsBothVehicles) {
  const std::string one = kExplicitVehicles.substr(0, kExplicitVehicles.find("\n\n") + 2);
  const std::string text = world() + "[control]\ngains = \"explicit\"\n\n" + one;
  const std::string message = error_of(text);
  EXPECT_THAT(message,
              HasSubstr(at(text, "[[control.vehicle]]") + "control.vehicle: expected two "
                                                          "[[control.vehicle]] entries, with id = 1 and id = 2"));
  const std::string none = world() + "[control]\ngains = \"explicit\"\n";
  EXPECT_THAT(error_of(none), HasSubstr("expected two [[control.vehicle]] entries"));
}

TEST(ParseScenario, ExplicitModeNeedsEveryGain) {
  const std::string text =
      world() + "[control]\ngains = \"explicit\"\n\n" + replace(kExplicitVehicles, "kd_psi = -0.4\n", "");
  EXPECT_THAT(error_of(text),
              HasSubstr(at(text, "[[control.vehicle]]", 2) + "missing required key "
                                                             "control.vehicle[1].kd_psi (expected a finite number)"));
}

TEST(ParseScenario, UnknownGainMode) {
  const std::string text = replace(minimal(), "[control]\n", "[control]\ngains = \"Designed\"\n");
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "gains =") + "control.gains = \"Designed\" is invalid: expected "
                                                              "one of \"designed\", \"explicit\""));
}

TEST(ParseScenario, DesignedModeNeedsEveryBaseGain) {
  const std::string text = replace(minimal(), "ki_z = 0.5\n", "");
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "[control]") + "missing required key control.ki_z (expected a "
                                                                "finite number)"));
}

TEST(ParseScenario, AttitudeGainMustBePositive) {
  const std::string text = replace(minimal(), "k_r = 4.0", "k_r = 0.0");
  EXPECT_THAT(error_of(text),
              HasSubstr(at(text, "k_r =") + "control.k_r = 0.0 is invalid: expected a finite number > 0"));
  const std::string explicit_text =
      world() + "[control]\ngains = \"explicit\"\n\n" + replace(kExplicitVehicles, "k_r = 5.0", "k_r = -5.0");
  EXPECT_THAT(error_of(explicit_text),
              HasSubstr(at(explicit_text, "k_r = -5.0") + "control.vehicle[1].k_r = -5.0 "
                                                          "is invalid: expected a finite number > 0"));
}

TEST(ParseScenario, MassEstimatesMustBeValid) {
  const std::string negative = replace(minimal(), "bar_mass_estimate = 0.5", "bar_mass_estimate = -0.1");
  EXPECT_THAT(error_of(negative),
              HasSubstr(at(negative, "bar_mass_estimate") + "control.bar_mass_estimate = -0.1 "
                                                            "is invalid: expected a finite number >= 0"));
  const std::string zero = minimal() + "[[control.vehicle]]\nid = 1\nmass_estimate = 0\n";
  EXPECT_THAT(error_of(zero), HasSubstr(at(zero, "mass_estimate = 0\n") + "control.vehicle[0].mass_estimate = 0 is "
                                                                          "invalid: expected a finite number > 0"));
}

TEST(ParseScenario, AFullyActuatedVehicleHasAnIdealAttitudeLoop) {
  // actuation = "full": k_r infinite, so the 1/k_r terms of (85a), (92a) vanish for that vehicle.
  const Scenario one =
      parse(minimal() + "[[control.vehicle]]\nid = 2\nactuation = \"full\"\n\n[[control.vehicle]]\nid = 1\n");
  EXPECT_FALSE(fully_actuated(one.control.vehicles[0].gains));
  EXPECT_EQ(one.control.vehicles[0].gains.k_r, 4.0);
  EXPECT_TRUE(fully_actuated(one.control.vehicles[1].gains));
  const Scenario under = parse(minimal());
  EXPECT_EQ(one.control.vehicles[0].gains.kd_x, under.control.vehicles[0].gains.kd_x);
  BaseGains ideal = under.control.base;
  ideal.k_r = kIdealAttitudeGain;
  EXPECT_DOUBLE_EQ(one.control.vehicles[1].gains.kd_x, design_gains(under.model, ideal)[1].kd_x);
  EXPECT_NE(one.control.vehicles[1].gains.kd_x, under.control.vehicles[1].gains.kd_x);

  // Both fully actuated: k_r is not used, and giving it is an error.
  const std::string both_full =
      "[[control.vehicle]]\nid = 1\nactuation = \"full\"\n\n"
      "[[control.vehicle]]\nid = 2\nactuation = \"full\"\n";
  std::string without_k_r = kControl;
  without_k_r.replace(without_k_r.find("k_r = 4.0\n"), 10, "");
  const Scenario both = parse(world() + without_k_r + both_full);
  EXPECT_TRUE(fully_actuated(both.control.vehicles[0].gains) && fully_actuated(both.control.vehicles[1].gains));
  const std::string with_k_r = minimal() + both_full;
  EXPECT_THAT(error_of(with_k_r),
              HasSubstr(at(with_k_r, "k_r = 4.0") + "control.k_r: is not used by a fully actuated"));
  const std::string unknown = minimal() + "[[control.vehicle]]\nid = 1\nactuation = \"ideal\"\n";
  EXPECT_THAT(error_of(unknown), HasSubstr("expected one of \"under\", \"full\""));
}

TEST(ParseScenario, AnExplicitFullyActuatedVehicleGivesNoAttitudeGain) {
  std::string vehicles = kExplicitVehicles;
  vehicles.replace(vehicles.find("k_r = 5.0\n"), 10, "actuation = \"full\"\n");
  const Scenario s = parse(world() + "[control]\ngains = \"explicit\"\n\n" + vehicles);
  EXPECT_EQ(s.control.vehicles[0].gains.k_r, 4.0);
  EXPECT_TRUE(fully_actuated(s.control.vehicles[1].gains));
  EXPECT_EQ(s.control.vehicles[1].gains.kd_x, 2.5);
}

}  // namespace
}  // namespace barsim
