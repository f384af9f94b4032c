// Unit tests for core/scenario/scenario: parse_scenario(), load_scenario()
// and initial_state(), against the format documented in docs/scenario.md.
#include "core/scenario/scenario.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "core/control/gain_design.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/control/saturation.hpp"
#include "core/model/constraints.hpp"
#include "core/model/equilibrium.hpp"
#include "core/sim/event_limits.hpp"

namespace barsim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

constexpr double kDeg = std::numbers::pi / 180.0;

// ---------------------------------------------------------------- helpers

/// [world] with the vehicles of the paper's experiment; g is left at its default.
std::string world(const std::string& d1 = "1.0", const std::string& d2 = "-1.0") {
  return "[world]\n"
         "\n"
         "[world.bar]\n"
         "mass = 1.48\n"
         "inertia = 1.2933\n"
         "\n"
         "[[world.vehicle]]\n"
         "id = 1\n"
         "mass = 2.22\n"
         "cable_length = 1.45\n"
         "attachment = " +
         d1 +
         "\n"
         "\n"
         "[[world.vehicle]]\n"
         "id = 2\n"
         "mass = 3.53\n"
         "cable_length = 1.2\n"
         "attachment = " +
         d2 +
         "\n"
         "\n";
}

const std::string kBaseGains =
    "kp_x = 1.0\n"
    "kd_x = 1.5\n"
    "kp_y = 1.1\n"
    "kd_y = 1.6\n"
    "kp_z = 2.0\n"
    "kd_z = 2.5\n"
    "ki_z = 0.5\n"
    "k_r = 4.0\n";

const std::string kControl = "[control]\n" + kBaseGains + "bar_mass_estimate = 0.5\n\n";

/// The minimal valid file: [world], [world.bar], two [[world.vehicle]], [control].
std::string minimal() { return world() + kControl; }

/// Explicit per-vehicle gains for both vehicles (vehicle 2 with a mass estimate).
const std::string kExplicitVehicles =
    "[[control.vehicle]]\n"
    "id = 1\n"
    "kp_x = 1.0\n"
    "kd_x = 2.0\n"
    "kp_y = 1.1\n"
    "kd_y = 2.1\n"
    "kp_psi = 0.1\n"
    "kd_psi = 0.2\n"
    "kp_z = 2.0\n"
    "kd_z = 3.0\n"
    "ki_z = 0.5\n"
    "k_r = 4.0\n"
    "\n"
    "[[control.vehicle]]\n"
    "id = 2\n"
    "kp_x = 1.5\n"
    "kd_x = 2.5\n"
    "kp_y = 1.6\n"
    "kd_y = 2.6\n"
    "kp_psi = -0.3\n"
    "kd_psi = -0.4\n"
    "kp_z = 2.5\n"
    "kd_z = 3.5\n"
    "ki_z = 0.6\n"
    "k_r = 5.0\n"
    "mass_estimate = 3.0\n"
    "\n";

/// 1-based line of the n-th occurrence of needle in text (0 if absent).
int line_of(const std::string& text, const std::string& needle, int occurrence = 1) {
  size_t pos = std::string::npos;
  size_t from = 0;
  for (int k = 0; k < occurrence; ++k) {
    pos = text.find(needle, from);
    if (pos == std::string::npos) return 0;
    from = pos + 1;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string at(const std::string& text, const std::string& needle, int occurrence = 1) {
  return "test.toml:" + std::to_string(line_of(text, needle, occurrence)) + ": ";
}

Scenario parse(const std::string& text) { return parse_scenario(text, "test.toml"); }

/// The message of the ScenarioError that parsing text throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError for:\n" << text;
  return "";
}

/// Replaces the first occurrence of from (which must exist) by to.
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::filesystem::path scenarios_dir() {
#ifdef BARSIM_SOURCE_DIR
  return std::filesystem::path(BARSIM_SOURCE_DIR) / "scenarios";
#else
  // tests/unit/scenario/test_scenario.cpp -> the repository root
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "scenarios";
#endif
}

void expect_gains_eq(const VehicleGains& a, const VehicleGains& b) {
  EXPECT_EQ(a.kp_x, b.kp_x);
  EXPECT_EQ(a.kd_x, b.kd_x);
  EXPECT_EQ(a.kp_y, b.kp_y);
  EXPECT_EQ(a.kd_y, b.kd_y);
  EXPECT_EQ(a.kp_psi, b.kp_psi);
  EXPECT_EQ(a.kd_psi, b.kd_psi);
  EXPECT_EQ(a.kp_z, b.kp_z);
  EXPECT_EQ(a.kd_z, b.kd_z);
  EXPECT_EQ(a.ki_z, b.ki_z);
  EXPECT_EQ(a.k_r, b.k_r);
}

void expect_unsaturated(const SaturationLimits& s) {
  for (double sigma :
       {s.position_x, s.velocity_x, s.position_y, s.velocity_y, s.position_z, s.velocity_z, s.yaw_rate, s.integral}) {
    EXPECT_TRUE(std::isinf(sigma) && sigma > 0.0);
  }
}

void expect_near(const Vector3& a, const Vector3& b, double tol) {
  EXPECT_LT((a - b).norm(), tol) << "a = " << a.transpose() << ", b = " << b.transpose();
}

// ---------------------------------------------------------------- minimal file and defaults

TEST(ParseScenario, MinimalFileParsesWithDocumentedDefaults) {
  const Scenario s = parse(minimal());
  EXPECT_EQ(s.source, "test.toml");
  EXPECT_EQ(s.name, "test");  // the file name without extension
  EXPECT_EQ(s.description, "");

  // [world]
  EXPECT_EQ(s.model.g(), 9.81);
  EXPECT_EQ(s.model.m(), 1.48);
  EXPECT_EQ(s.model.J(), 1.2933);
  EXPECT_EQ(s.model.m_vehicle(0), 2.22);
  EXPECT_EQ(s.model.m_vehicle(1), 3.53);
  EXPECT_EQ(s.model.l(0), 1.45);
  EXPECT_EQ(s.model.l(1), 1.2);
  EXPECT_EQ(s.model.d(0), 1.0);
  EXPECT_EQ(s.model.d(1), -1.0);
  EXPECT_EQ(s.model.parameters().vehicle[0].id, 1);
  EXPECT_EQ(s.model.parameters().vehicle[1].id, 2);

  // [control]
  EXPECT_EQ(s.control.mode, GainMode::kDesigned);
  EXPECT_EQ(s.control.base.kp_x, 1.0);
  EXPECT_EQ(s.control.base.kd_x, 1.5);
  EXPECT_EQ(s.control.base.kp_y, 1.1);
  EXPECT_EQ(s.control.base.kd_y, 1.6);
  EXPECT_EQ(s.control.base.kp_z, 2.0);
  EXPECT_EQ(s.control.base.kd_z, 2.5);
  EXPECT_EQ(s.control.base.ki_z, 0.5);
  EXPECT_EQ(s.control.base.k_r, 4.0);
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_EQ(s.control.vehicles[i].bar_mass_estimate, 0.5);
    EXPECT_EQ(s.control.vehicles[i].vehicle_mass_estimate, s.model.m_vehicle(i));  // default: the true mass
    expect_unsaturated(s.control.vehicles[i].saturation);
  }

  // [simulation], [analysis]
  EXPECT_EQ(s.simulation.control_period, 0.01);
  EXPECT_EQ(s.simulation.substeps, 1);
  EXPECT_EQ(s.simulation.duration, 20.0);
  EXPECT_EQ(s.simulation.record_every, 1);
  EXPECT_EQ(s.simulation.steps(), 2000);
  EXPECT_EQ(s.simulation.plant().step, 0.01);
  EXPECT_EQ(s.simulation.plant().substeps, 1);
  EXPECT_EQ(s.analysis_lambda, 10.0);

  // timeline: one setpoint at the origin, yaw 0, at t = 0; no disturbances
  ASSERT_EQ(s.setpoints.size(), 1u);
  EXPECT_EQ(s.setpoints[0].sequence, 1u);
  EXPECT_EQ(s.setpoints[0].time, 0.0);
  EXPECT_EQ(s.setpoints[0].setpoint.p_W, Vector3::Zero());
  EXPECT_EQ(s.setpoints[0].setpoint.yaw, 0.0);
  EXPECT_EQ(s.setpoints[0].setpoint.pitch, 0.0);
  EXPECT_TRUE(s.disturbances.empty());

  // [initial]: at the first setpoint, cables and thrusts vertical
  EXPECT_EQ(s.initial.bar_position, Vector3::Zero());
  EXPECT_EQ(s.initial.bar_yaw, 0.0);
  EXPECT_EQ(s.initial.bar_pitch, 0.0);
  EXPECT_EQ(s.initial.bar_velocity, Vector3::Zero());
  EXPECT_EQ(s.initial.bar_angular_velocity, Vector3::Zero());
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_EQ(s.initial.cable_direction[i], kE3);
    EXPECT_EQ(s.initial.thrust_direction[i], kE3);
    EXPECT_FALSE(s.initial.vehicle_velocity[i].has_value());
    EXPECT_EQ(s.initial.integral[i], 0.0);
  }
}

TEST(ParseScenario, WorldHeaderAndBarMassEstimateAreOptional) {
  std::string text = replace(minimal(), "[world]\n", "");
  text = replace(text, "bar_mass_estimate = 0.5\n", "");
  const Scenario s = parse(text);
  EXPECT_EQ(s.model.g(), 9.81);
  EXPECT_EQ(s.control.vehicles[0].bar_mass_estimate, 0.0);
  EXPECT_EQ(s.control.vehicles[1].bar_mass_estimate, 0.0);
}

TEST(ParseScenario, ScenarioTableAndGravity) {
  const std::string text = "[scenario]\nname = \"lift\"\ndescription = \"a test\"\n\n" +
                           replace(minimal(), "[world]\n", "[world]\ng = 9.5\n");
  const Scenario s = parse(text);
  EXPECT_EQ(s.name, "lift");
  EXPECT_EQ(s.description, "a test");
  EXPECT_EQ(s.model.g(), 9.5);
  // An empty name falls back to the file name.
  EXPECT_EQ(parse_scenario("[scenario]\nname = \"\"\n" + minimal(), "dir/run_3.toml").name, "run_3");
}

TEST(ParseScenario, VehicleEntriesMayComeInAnyOrder) {
  const std::string text =
      "[world.bar]\nmass = 1.0\ninertia = 1.0\n\n"
      "[[world.vehicle]]\nid = 2\nmass = 3.0\ncable_length = 1.0\nattachment = -0.5\n\n"
      "[[world.vehicle]]\nid = 1\nmass = 2.0\ncable_length = 1.5\nattachment = 0.7\n\n" +
      kControl;
  const Scenario s = parse(text);
  EXPECT_EQ(s.model.m_vehicle(0), 2.0);
  EXPECT_EQ(s.model.l(0), 1.5);
  EXPECT_EQ(s.model.d(0), 0.7);
  EXPECT_EQ(s.model.m_vehicle(1), 3.0);
  EXPECT_EQ(s.model.d(1), -0.5);
}

TEST(ParseScenario, IntegersAreAcceptedAsNumbers) {
  const Scenario s = parse(replace(replace(minimal(), "mass = 1.48", "mass = 2"), "kp_x = 1.0", "kp_x = 3"));
  EXPECT_EQ(s.model.m(), 2.0);
  EXPECT_EQ(s.control.base.kp_x, 3.0);
}

// ---------------------------------------------------------------- shipped scenarios

TEST(LoadScenario, ShippedExperiment) {
  const std::filesystem::path path = scenarios_dir() / "experiment.toml";
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.source, path.string());
  EXPECT_EQ(s.name, "experiment");
  EXPECT_THAT(s.description, HasSubstr("ICRA 2018"));
  EXPECT_EQ(s.model.m(), 1.48);
  EXPECT_NEAR(s.model.J(), 0.28 * 4.0 / 12.0 + 2.0 * 0.6, 1e-12);
  EXPECT_EQ(s.model.m_vehicle(0), 2.22);
  EXPECT_EQ(s.model.m_vehicle(1), 3.53);
  EXPECT_EQ(s.model.l(0), 1.45);
  EXPECT_EQ(s.model.l(1), 1.2);
  EXPECT_EQ(s.model.d(0), 1.0);
  EXPECT_EQ(s.model.d(1), -1.0);
  EXPECT_EQ(s.control.mode, GainMode::kDesigned);
  EXPECT_EQ(s.control.vehicles[0].bar_mass_estimate, 0.0);
  EXPECT_EQ(s.simulation.duration, 130.0);
  EXPECT_EQ(s.simulation.steps(), 13000);

  ASSERT_EQ(s.setpoints.size(), 4u);
  const double times[] = {0.0, 55.0, 60.0, 80.0};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(s.setpoints[k].time, times[k]);
    EXPECT_EQ(s.setpoints[k].sequence, k + 1);
  }
  EXPECT_EQ(s.setpoints[0].setpoint.p_W, Vector3(0.4, -0.5, 0.4));
  EXPECT_NEAR(s.setpoints[0].setpoint.yaw, std::numbers::pi / 2.0, 1e-15);
  EXPECT_EQ(s.setpoints[2].setpoint.yaw, 0.0);
  EXPECT_EQ(s.setpoints[3].setpoint.p_W, Vector3(0.9, 0.0, 0.4));

  ASSERT_EQ(s.disturbances.size(), 2u);
  EXPECT_EQ(s.disturbances[0].time, 100.0);
  EXPECT_EQ(s.disturbances[0].duration, 0.2);
  EXPECT_EQ(s.disturbances[0].target, DisturbanceTarget::kVehicle2);
  EXPECT_EQ(s.disturbances[0].force, Vector3(0.0, 25.0, 0.0));
  EXPECT_EQ(s.disturbances[0].label, "impulse on Tarot FY680");
  EXPECT_EQ(s.disturbances[1].target, DisturbanceTarget::kVehicle1);
  EXPECT_EQ(s.disturbances[1].force, Vector3(0.0, 20.0, 0.0));
  EXPECT_EQ(s.setpoints[1].label, "translate +x");

  // The bar starts at the first setpoint, the integrators at their equilibrium.
  EXPECT_EQ(s.initial.bar_position, Vector3(0.4, -0.5, 0.4));
  EXPECT_NEAR(s.initial.bar_yaw, std::numbers::pi / 2.0, 1e-15);
  EXPECT_TRUE(s.initial.integrators_at_equilibrium);
  const InitialState x0 = initial_state(s);
  EXPECT_LT(constraint_residual(s.model, x0.x), 1e-12);
  const auto xi_star = equilibrium_integrators(s.model, s.control.vehicles);
  EXPECT_EQ(x0.xi[0], xi_star[0]);
  EXPECT_EQ(x0.xi[1], xi_star[1]);
  EXPECT_TRUE(s.control.vehicles[0].saturation.all_finite());
}

TEST(LoadScenario, ShippedSymmetric) {
  const Scenario s = load_scenario(scenarios_dir() / "symmetric.toml");
  EXPECT_EQ(s.name, "symmetric");
  EXPECT_EQ(s.simulation.duration, 40.0);
  EXPECT_EQ(s.initial.bar_position, Vector3(0.3, -0.2, 0.9));
  EXPECT_NEAR(s.initial.bar_yaw, 15.0 * kDeg, 1e-15);
  ASSERT_EQ(s.setpoints.size(), 1u);
  EXPECT_EQ(s.setpoints[0].setpoint.p_W, Vector3(0.0, 0.0, 1.0));
  // Symmetric system: equal gains for both vehicles and no yaw gains.
  const VehicleGains& k1 = s.control.vehicles[0].gains;
  const VehicleGains& k2 = s.control.vehicles[1].gains;
  EXPECT_NEAR(k1.kp_x, k2.kp_x, 1e-12);
  EXPECT_NEAR(k1.kd_y, k2.kd_y, 1e-12);
  EXPECT_NEAR(k1.kp_z, k2.kp_z, 1e-12);
  EXPECT_NEAR(k1.kp_psi, 0.0, 1e-12);
  EXPECT_NEAR(k2.kd_psi, 0.0, 1e-12);
  const InitialState x0 = initial_state(s);
  EXPECT_LT(constraint_residual(s.model, x0.x), 1e-12);
  expect_near(x0.x.p(), Vector3(0.3, -0.2, 0.9), 1e-12);
  expect_near(x0.x.n(), bar_direction(15.0 * kDeg, 0.0), 1e-12);
}

TEST(LoadScenario, MissingFile) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "barsim_no_such_scenario.toml";
  try {
    load_scenario(path);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    EXPECT_THAT(e.what(), HasSubstr("cannot open the scenario file"));
  }
}

TEST(LoadScenario, ErrorsNameTheFilePath) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "barsim_bad_scenario.toml";
  const std::string text = replace(minimal(), "inertia = 1.2933", "inertia = -1.0");
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    load_scenario(path);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string() + ":" + std::to_string(line_of(text, "inertia")) +
                                    ": world.bar.inertia = -1.0 is invalid: expected a finite number > 0"));
  }
  std::filesystem::remove(path);
}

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

// ---------------------------------------------------------------- errors: syntax, structure, types

TEST(ParseScenarioErrors, TomlSyntaxErrorHasFileAndLine) {
  const std::string text = minimal() + "[simulation]\nduration = = 3\n";
  const std::string message = error_of(text);
  EXPECT_THAT(message, HasSubstr("test.toml:" + std::to_string(line_of(text, "duration = = 3")) + ":"));
  EXPECT_THAT(message, HasSubstr("TOML syntax error"));
  EXPECT_THAT(error_of("[world\n"), HasSubstr("test.toml:1:"));
  // A duplicate key is a TOML error too.
  const std::string duplicate = replace(minimal(), "inertia = 1.2933\n", "inertia = 1.2933\ninertia = 1.3\n");
  EXPECT_THAT(error_of(duplicate), HasSubstr("test.toml:" + std::to_string(line_of(duplicate, "inertia", 2)) + ":"));
  EXPECT_THAT(error_of(duplicate), HasSubstr("TOML syntax error"));
}

TEST(ParseScenarioErrors, MissingRequiredTables) {
  EXPECT_THAT(error_of(""), HasSubstr("test.toml:1: world: missing required table [world] (bar and vehicles)"));
  EXPECT_THAT(error_of(kControl), HasSubstr("world: missing required table [world]"));
  const std::string no_bar = "[world]\ng = 9.81\n\n" + world().substr(world().find("[[world.vehicle]]")) + kControl;
  EXPECT_THAT(error_of(no_bar),
              HasSubstr("test.toml:1: world.bar: missing required table [world.bar] (mass, inertia)"));
  EXPECT_THAT(error_of(world()), HasSubstr("control: missing required table [control] (gains)"));
}

TEST(ParseScenarioErrors, MissingRequiredKey) {
  const std::string text = replace(minimal(), "inertia = 1.2933\n", "");
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "[world.bar]") + "missing required key world.bar.inertia "
                                                                  "(expected a finite number > 0)"));
  const std::string no_attachment = replace(minimal(), "attachment = -1.0\n", "");
  EXPECT_THAT(error_of(no_attachment), HasSubstr(at(no_attachment, "[[world.vehicle]]", 2) +
                                                 "missing required key "
                                                 "world.vehicle[1].attachment (expected a finite number)"));
  const std::string no_id = replace(minimal(), "id = 2\n", "");
  EXPECT_THAT(error_of(no_id),
              HasSubstr(at(no_id, "[[world.vehicle]]", 2) + "missing required key "
                                                            "world.vehicle[1].id (expected an integer in [1, 2])"));
}

TEST(ParseScenarioErrors, NeedsBothVehicles) {
  const std::string w = world();
  const std::string text = w.substr(0, w.find("[[world.vehicle]]", w.find("id = 1"))) + kControl;
  EXPECT_THAT(error_of(text),
              HasSubstr(at(text, "[[world.vehicle]]") + "world.vehicle: expected two "
                                                        "[[world.vehicle]] entries, with id = 1 and id = 2"));
  const std::string as_table = replace(minimal(), "[[world.vehicle]]", "[world.vehicle]");
  EXPECT_THAT(error_of(replace(as_table, "[[world.vehicle]]", "[world.vehicle2]")),
              HasSubstr("expected an array of tables [[world.vehicle]]"));
}

TEST(ParseScenarioErrors, WrongType) {
  const std::string text = replace(minimal(), "mass = 1.48", "mass = \"heavy\"");
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "\"heavy\"") + "world.bar.mass = \"heavy\" is invalid: expected "
                                                                "a finite number > 0"));
  const std::string boolean = replace(minimal(), "kd_z = 2.5", "kd_z = true");
  // (the value itself is rendered as 1, see WrongTypeRendersTheValueAsWritten)
  EXPECT_THAT(error_of(boolean), HasSubstr(at(boolean, "kd_z") + "control.kd_z = "));
  EXPECT_THAT(error_of(boolean), HasSubstr(" is invalid: expected a finite number"));
  const std::string array = replace(minimal(), "cable_length = 1.2", "cable_length = [1.2]");
  EXPECT_THAT(error_of(array), HasSubstr("world.vehicle[1].cable_length = [1.2] is invalid: expected a finite "
                                         "number > 0"));
  const std::string substeps = minimal() + "[simulation]\nsubsteps = 2.5\n";
  EXPECT_THAT(error_of(substeps), HasSubstr(at(substeps, "substeps") + "simulation.substeps = 2.5 is invalid: "
                                                                       "expected an integer in [1, 1000]"));
  const std::string table = "simulation = 3\n" + minimal();
  EXPECT_THAT(error_of(table), HasSubstr("test.toml:1: simulation = 3 is invalid: expected a table [simulation]"));
}

TEST(ParseScenarioErrors, NonFiniteAndOutOfRangeNumbers) {
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"mass = 1.48", "mass = -1.48", "world.bar.mass = -1.48 is invalid: expected a finite number > 0"},
      {"mass = 1.48", "mass = 0", "world.bar.mass = 0 is invalid: expected a finite number > 0"},
      {"mass = 1.48", "mass = nan", "world.bar.mass = nan is invalid: expected a finite number > 0"},
      {"inertia = 1.2933", "inertia = inf", "world.bar.inertia = inf is invalid: expected a finite number > 0"},
      {"mass = 2.22", "mass = -2.22", "world.vehicle[0].mass = -2.22 is invalid: expected a finite number > 0"},
      {"cable_length = 1.2", "cable_length = 0.0",
       "world.vehicle[1].cable_length = 0.0 is invalid: expected a finite number > 0"},
      {"attachment = -1.0", "attachment = -inf",
       "world.vehicle[1].attachment = -inf is invalid: expected a finite "
       "number"},
      {"attachment = 1.0", "attachment = nan",
       "world.vehicle[0].attachment = nan is invalid: expected a finite "
       "number"},
      {"id = 2", "id = 3", "world.vehicle[1].id = 3 is invalid: expected an integer in [1, 2]"},
      {"id = 1", "id = 0", "world.vehicle[0].id = 0 is invalid: expected an integer in [1, 2]"},
      {"kp_x = 1.0", "kp_x = inf", "control.kp_x = inf is invalid: expected a finite number"},
  };
  for (const Case& c : cases) {
    const std::string text = replace(minimal(), c.from, c.to);
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.to) + c.message)) << c.to;
  }
  const std::string g = replace(minimal(), "[world]\n", "[world]\ng = 0\n");
  EXPECT_THAT(error_of(g), HasSubstr(at(g, "g = 0") + "world.g = 0 is invalid: expected a finite number > 0"));
}

TEST(ParseScenarioErrors, AttachmentsOfTheSameSign) {
  const std::string text = world("1.0", "0.5") + kControl;
  const std::string message = error_of(text);
  EXPECT_THAT(message, HasSubstr(at(text, "[[world.vehicle]]") + "world.vehicle: attachments d1 = 1 (line " +
                                 std::to_string(line_of(text, "attachment = 1.0")) + ") and d2 = 0.5 (line " +
                                 std::to_string(line_of(text, "attachment = 0.5")) +
                                 ") are invalid: expected non-zero values of opposite signs"));
  EXPECT_THAT(message, HasSubstr("Remark 3"));
  EXPECT_THAT(error_of(world("-1.0", "-0.5") + kControl), HasSubstr("d1 = -1 (line"));
  EXPECT_THAT(error_of(world("0.0", "-1.0") + kControl), HasSubstr("expected non-zero values of opposite signs"));
  EXPECT_THAT(error_of(world("1.0", "0") + kControl), HasSubstr("and d2 = 0 (line"));
}

/// world() with [world.bar] length = L instead of the inertia and without the attachments.
std::string rod_world(const std::string& length) {
  std::string text = replace(world(), "inertia = 1.2933\n", "length = " + length + "\n");
  text = replace(text, "attachment = 1.0\n", "");
  return replace(text, "attachment = -1.0\n", "");
}

TEST(ParseScenario, ABarsLengthPutsTheCablesAtItsTipsAndGivesARodsInertia) {
  const Scenario s = parse(rod_world("1.6") + kControl);
  EXPECT_EQ(s.model.d(0), 0.8);
  EXPECT_EQ(s.model.d(1), -0.8);
  EXPECT_DOUBLE_EQ(s.model.J(), 1.48 * 1.6 * 1.6 / 12.0);  // a uniform rod about its centre
  // The same system as the one with the values given explicitly.
  const Scenario explicit_values =
      parse(replace(world("0.8", "-0.8"), "1.2933", fmt::format("{}", 1.48 * 1.6 * 1.6 / 12.0)) + kControl);
  EXPECT_EQ(s.model.J(), explicit_values.model.J());
  EXPECT_EQ(s.model.d(0), explicit_values.model.d(0));
}

TEST(ParseScenario, ExplicitAttachmentsAndInertiaWinOverTheLength) {
  // The experiment's bar: 2 m, plates at the tips (not a uniform rod), one cable 0.3 m inside a tip.
  std::string text = replace(world("0.7", "-1.0"), "inertia = 1.2933\n", "length = 2.0\ninertia = 1.2933\n");
  const Scenario s = parse(text + kControl);
  EXPECT_EQ(s.model.d(0), 0.7);
  EXPECT_EQ(s.model.d(1), -1.0);
  EXPECT_EQ(s.model.J(), 1.2933);
  // Only one given: the other is at its tip.
  text = replace(rod_world("2.0"), "cable_length = 1.2\n", "cable_length = 1.2\nattachment = -0.5\n");
  const Scenario one = parse(text + kControl);
  EXPECT_EQ(one.model.d(0), 1.0);
  EXPECT_EQ(one.model.d(1), -0.5);
}

TEST(ParseScenarioErrors, ABarsLengthBoundsItsAttachmentsAndInertia) {
  const std::string beyond = replace(world("1.2", "-1.0"), "inertia = 1.2933\n", "length = 2.0\n") + kControl;
  EXPECT_THAT(error_of(beyond), HasSubstr(at(beyond, "attachment = 1.2") +
                                          "world.vehicle[0].attachment = 1.2 is invalid: expected |attachment| <= "
                                          "length / 2 = 1 m: the cable is attached on the bar, whose tips are at -1 m "
                                          "and +1 m"));
  // J <= m L^2 / 4: all the mass at the tips is the most a bar of that length can have.
  const std::string heavy = replace(rod_world("1.0"), "length = 1.0\n", "length = 1.0\ninertia = 0.5\n") + kControl;
  EXPECT_THAT(error_of(heavy), HasSubstr(at(heavy, "inertia = 0.5") +
                                         "world.bar.inertia = 0.5 is invalid: expected at most mass * length^2 / 4 = "
                                         "0.37 kg m^2, the inertia of a 1 m bar with all its mass at the tips"));
  const std::string zero = rod_world("0") + kControl;
  EXPECT_THAT(error_of(zero),
              HasSubstr(at(zero, "length = 0") + "world.bar.length = 0 is invalid: expected a finite number > 0"));
  // Without a length, the inertia and the attachments are required as before.
  const std::string neither = replace(world(), "inertia = 1.2933\n", "") + kControl;
  EXPECT_THAT(error_of(neither), HasSubstr("missing required key world.bar.inertia (expected a finite number > 0)"));
}

TEST(ParseScenarioErrors, DuplicateVehicleIdNamesBothLines) {
  const std::string text = replace(minimal(), "id = 2", "id = 1");
  const std::string message = error_of(text);
  EXPECT_THAT(message, HasSubstr(at(text, "id = 1", 2) +
                                 "world.vehicle[1].id: duplicate vehicle id 1: already "
                                 "given at line " +
                                 std::to_string(line_of(text, "id = 1", 1)) + "; expected ids 1 and 2 once each"));

  const std::string initial = minimal() + "[[initial.vehicle]]\nid = 2\n\n[[initial.vehicle]]\nid = 2\n";
  EXPECT_THAT(error_of(initial), HasSubstr(at(initial, "id = 2", 3) +
                                           "initial.vehicle[1].id: duplicate vehicle id 2: "
                                           "already given at line " +
                                           std::to_string(line_of(initial, "id = 2", 2))));
  const std::string control = minimal() + "[[control.vehicle]]\nid = 1\n\n[[control.vehicle]]\nid = 1\n";
  EXPECT_THAT(error_of(control), HasSubstr("control.vehicle[1].id: duplicate vehicle id 1"));
}

// ---------------------------------------------------------------- errors: unknown keys

TEST(ParseScenarioErrors, UnknownKeySuggestsTheNearestKey) {
  const std::string text = minimal() + "[simulation]\nduraton = 3.0\n";
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "duraton") + "unknown key simulation.duraton in [simulation]; did "
                                                              "you mean 'duration'?"));
  const std::string vehicle = replace(minimal(), "cable_length = 1.2\n", "cable_length = 1.2\ncable_lenght = 1.2\n");
  EXPECT_THAT(error_of(vehicle), HasSubstr(at(vehicle, "cable_lenght") +
                                           "unknown key "
                                           "world.vehicle[1].cable_lenght in [world.vehicle[1]]; did you mean "
                                           "'cable_length'?"));
  const std::string saturation = minimal() + "[control.saturation]\npositon_x = 1.0\n";
  EXPECT_THAT(error_of(saturation), HasSubstr("unknown key control.saturation.positon_x in [control.saturation]; "
                                              "did you mean 'position_x'?"));
  const std::string timeline = minimal() + "[[timeline.setpoints]]\ntime = 0.0\nposition = [0, 0, 1]\n";
  EXPECT_THAT(error_of(timeline), HasSubstr(at(timeline, "[[timeline.setpoints]]") +
                                            "unknown key "
                                            "timeline.setpoints in [timeline]; did you mean 'setpoint'?"));
  const std::string meta = "[scenario]\nnmae = \"x\"\n" + minimal();
  EXPECT_THAT(error_of(meta), HasSubstr("test.toml:2: unknown key scenario.nmae in [scenario]; did you mean 'name'?"));
  const std::string bar = replace(minimal(), "inertia = 1.2933\n", "inertia = 1.2933\nmas = 1.0\n");
  EXPECT_THAT(error_of(bar), HasSubstr("unknown key world.bar.mas in [world.bar]; did you mean 'mass'?"));
}

TEST(ParseScenarioErrors, MisspeltRequiredKeyIsReported) {
  // The required key is missing, so that is what is reported (before the unknown key).
  const std::string text = replace(minimal(), "cable_length = 1.2", "cable_lenght = 1.2");
  const std::string message = error_of(text);
  EXPECT_THAT(message, HasSubstr("test.toml:"));
  EXPECT_THAT(message, HasSubstr("cable_length"));
}

TEST(ParseScenarioErrors, UnknownKeyWithoutSuggestionListsValidKeys) {
  const std::string text = "title = \"x\"\n" + minimal();
  EXPECT_THAT(error_of(text), HasSubstr("test.toml:1: unknown key title in [top level]; valid keys here: analysis, "
                                        "control, initial, scenario, simulation, timeline, verdict, world"));
  const std::string world_key = replace(minimal(), "[world]\n", "[world]\ngravity_vector = [0, 0, -1]\n");
  EXPECT_THAT(error_of(world_key),
              HasSubstr(at(world_key, "gravity_vector") + "unknown key world.gravity_vector in "
                                                          "[world]; valid keys here: bar, g, vehicle"));
  const std::string control = minimal() + "colour = \"red\"\n";  // still inside [control]
  EXPECT_THAT(error_of(control), HasSubstr("unknown key control.colour in [control]; valid keys here: "));
  EXPECT_THAT(error_of(control), HasSubstr("bar_mass_estimate"));
}

TEST(ParseScenarioErrors, UnknownTableIsReported) {
  const std::string text = minimal() + "[simulaton]\nduration = 3.0\n";
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "[simulaton]") + "unknown key simulaton in [top level]; did you "
                                                                  "mean 'simulation'?"));
}

// ---------------------------------------------------------------- simulation and analysis

TEST(ParseScenario, SimulationSettings) {
  const Scenario s = parse(minimal() +
                           "[simulation]\ncontrol_period = 0.005\nsubsteps = 4\nduration = 2.5\n"
                           "record_every = 10\n\n[analysis]\nlambda = 3.5\n");
  EXPECT_EQ(s.simulation.control_period, 0.005);
  EXPECT_EQ(s.simulation.substeps, 4);
  EXPECT_EQ(s.simulation.duration, 2.5);
  EXPECT_EQ(s.simulation.record_every, 10);
  EXPECT_EQ(s.simulation.steps(), 500);
  EXPECT_EQ(s.simulation.plant().step, 0.005);
  EXPECT_EQ(s.simulation.plant().substeps, 4);
  EXPECT_EQ(s.analysis_lambda, 3.5);
  // steps = ceil(duration / control_period), a time within 1e-9 h of a step counting as that step
  EXPECT_EQ(parse(minimal() + "[simulation]\ncontrol_period = 0.1\nduration = 0.25\n").simulation.steps(), 3);
  EXPECT_EQ(parse(minimal() + "[simulation]\ncontrol_period = 0.1\nduration = 0.3\n").simulation.steps(), 3);
  // the limits themselves are admissible
  const Scenario edge = parse(minimal() +
                              "[simulation]\ncontrol_period = 1\nsubsteps = 1000\nduration = 1e7\n"
                              "record_every = 1000000\n");
  EXPECT_EQ(edge.simulation.steps(), 10'000'000);
}

TEST(ParseScenarioErrors, SimulationRanges) {
  struct Case {
    std::string line, message;
  };
  const Case cases[] = {
      {"control_period = 0", "simulation.control_period = 0 is invalid: expected a number in [1e-05, 1]"},
      {"control_period = 1.5", "simulation.control_period = 1.5 is invalid: expected a number in [1e-05, 1]"},
      {"control_period = 1e-9", "simulation.control_period = 1e-09 is invalid: expected a number in [1e-05, 1]"},
      {"substeps = 0", "simulation.substeps = 0 is invalid: expected an integer in [1, 1000]"},
      {"substeps = 1001", "simulation.substeps = 1001 is invalid: expected an integer in [1, 1000]"},
      {"duration = 0", "simulation.duration = 0 is invalid: expected a number in (0, 10000000]"},
      {"duration = -5", "simulation.duration = -5 is invalid: expected a number in (0, 10000000]"},
      {"record_every = 0", "simulation.record_every = 0 is invalid: expected an integer in [1, 1000000]"},
  };
  for (const Case& c : cases) {
    const std::string text = minimal() + "[simulation]\n" + c.line + "\n";
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.line) + c.message)) << c.line;
  }
  for (const char* value : {"0", "5e-324", "1e308"}) {
    const std::string lambda = minimal() + "[analysis]\nlambda = " + value + "\n";
    EXPECT_THAT(error_of(lambda), HasSubstr(at(lambda, "lambda") + "analysis.lambda = "));
    EXPECT_THAT(error_of(lambda), HasSubstr(" is invalid: expected a number in [0.001, 1000]"));
  }
}

// ---------------------------------------------------------------- verdict

TEST(ParseScenario, VerdictBandsAndWindow) {
  const VerdictSettings defaults = parse(minimal()).verdict;  // docs/analysis.md, "Settled and converged"
  EXPECT_EQ(defaults.position_band, 0.02);
  EXPECT_EQ(defaults.angle_band, 2.0 * kDeg);
  EXPECT_EQ(defaults.speed_band, 0.05);
  EXPECT_EQ(defaults.angular_rate_band, 5.0 * kDeg);
  EXPECT_EQ(defaults.window, 3.0);
  const VerdictSettings v = parse(minimal() +
                                  "[verdict]\nposition_band = 0.05\nangle_band_deg = 3\nspeed_band = 0.1\n"
                                  "angular_rate_band_deg = 8\nwindow = 5\n")
                                .verdict;
  EXPECT_EQ(v.position_band, 0.05);
  EXPECT_NEAR(v.angle_band, 3.0 * kDeg, 1e-16);
  EXPECT_EQ(v.speed_band, 0.1);
  EXPECT_NEAR(v.angular_rate_band, 8.0 * kDeg, 1e-16);
  EXPECT_EQ(v.window, 5.0);
  EXPECT_EQ(parse(minimal() + "[verdict]\nwindow = 1.5\n").verdict.speed_band, 0.05)
      << "an absent key keeps its default";
}

TEST(ParseScenarioErrors, VerdictValues) {
  struct Case {
    std::string line, message;
  };
  const Case cases[] = {
      {"position_band = 0", "verdict.position_band = 0 is invalid: expected a finite number > 0"},
      {"angle_band_deg = -2", "verdict.angle_band_deg = -2 is invalid: expected a finite number > 0"},
      {"speed_band = \"slow\"", "verdict.speed_band = \"slow\" is invalid: expected a finite number > 0"},
      {"angular_rate_band_deg = inf", "verdict.angular_rate_band_deg = inf is invalid: expected a finite number > 0"},
      {"window = 0", "verdict.window = 0 is invalid: expected a finite number > 0"},
      // The summary keeps every sample of the window: at most 1e6 control periods.
      {"window = 20000",
       "verdict.window = 20000 is invalid: expected at most 1e+06 control periods (10000 s at "
       "control_period = 0.01 s): the summary keeps every sample of the window"},
      {"speed_bnad = 0.1", "unknown key verdict.speed_bnad in [verdict]; did you mean 'speed_band'?"},
  };
  for (const Case& c : cases) {
    const std::string text = minimal() + "[verdict]\n" + c.line + "\n";
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.line) + c.message)) << c.line;
  }
}

TEST(ParseScenarioErrors, TooManySteps) {
  const std::string text = minimal() + "[simulation]\ncontrol_period = 1e-5\nduration = 1e5\n";
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "duration") + "simulation.duration: 100000 s at a control period of "
                                                               "1e-05 s is 10000000000 steps: expected at most 2e9"));
}

// duration / control_period beyond the int64 range would overflow in
// first_step_at(): the smallest control period keeps every count in range.
TEST(ParseScenarioErrors, StepCountOverflowIsRejected) {
  const std::string text = minimal() + "[simulation]\ncontrol_period = 1e-15\nduration = 1e5\n";
  EXPECT_THAT(error_of(text), HasSubstr(at(text, "control_period") + "simulation.control_period = 1e-15 is invalid"));
}

TEST(ParseScenarioErrors, DurationOverrideHasTheFilesLimits) {
  Scenario s = parse(minimal() + "[simulation]\ncontrol_period = 0.01\n");
  override_duration(s, 20000.0);
  EXPECT_EQ(s.simulation.steps(), 2'000'000);
  EXPECT_THAT([&] { override_duration(s, 2e7 + 1.0); },
              ThrowsMessage<ScenarioError>(HasSubstr(
                  "--duration 20000001: 20000001 s at a control period of 0.01 s is 2000000100 steps: expected at most "
                  "2e9")));
  EXPECT_THAT([&] { override_duration(s, -1.0); },
              ThrowsMessage<ScenarioError>(HasSubstr("--duration -1: expected a finite duration > 0 s")));
  EXPECT_EQ(s.simulation.steps(), 2'000'000) << "a refused override changes nothing";
}

// ---------------------------------------------------------------- timeline: setpoints

TEST(ParseScenario, SetpointsAreSortedAndNumbered) {
  const Scenario s = parse(minimal() +
                           "[[timeline.setpoint]]\ntime = 5.0\nposition = [1, 2, 3]\nyaw_deg = 90\npitch_deg = -30\n\n"
                           "[[timeline.setpoint]]\ntime = 0\nposition = [0.5, 0.0, 1.0]\nyaw_deg = -45.0\n\n"
                           "[[timeline.setpoint]]\ntime = 5.0\nposition = [4, 5, 6]\n");
  ASSERT_EQ(s.setpoints.size(), 3u);
  EXPECT_EQ(s.setpoints[0].time, 0.0);
  EXPECT_EQ(s.setpoints[0].setpoint.p_W, Vector3(0.5, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(s.setpoints[0].setpoint.yaw, -std::numbers::pi / 4.0);
  EXPECT_EQ(s.setpoints[0].setpoint.pitch, 0.0);
  EXPECT_EQ(s.setpoints[1].time, 5.0);
  EXPECT_EQ(s.setpoints[1].setpoint.p_W, Vector3(1.0, 2.0, 3.0));  // equal times keep the file order
  EXPECT_DOUBLE_EQ(s.setpoints[1].setpoint.yaw, std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(s.setpoints[1].setpoint.pitch, -std::numbers::pi / 6.0);
  EXPECT_EQ(s.setpoints[2].setpoint.p_W, Vector3(4.0, 5.0, 6.0));
  EXPECT_EQ(s.setpoints[2].setpoint.yaw, 0.0);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(s.setpoints[k].sequence, k + 1);
  // [initial] defaults to the first setpoint.
  EXPECT_EQ(s.initial.bar_position, Vector3(0.5, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(s.initial.bar_yaw, -std::numbers::pi / 4.0);
}

TEST(ParseScenario, ASetpointCarriesANormalForceInNewtonsOrAsARatio) {
  // r = F* / (m g / 2), companion eq. 104; the bar's mass is 1.48 kg.
  const Scenario s = parse(minimal() +
                           "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\nnormal_force = 3.5\n\n"
                           "[[timeline.setpoint]]\ntime = 1\nposition = [0, 0, 1]\nnormal_force_ratio = 0.5\n\n"
                           "[[timeline.setpoint]]\ntime = 2\nposition = [0, 0, 1]\n");
  EXPECT_EQ(s.setpoints[0].setpoint.normal_force, 3.5);
  EXPECT_DOUBLE_EQ(s.setpoints[1].setpoint.normal_force, 0.5 * 1.48 * s.model.g() / 2.0);
  EXPECT_EQ(s.setpoints[2].setpoint.normal_force, 0.0);
}

TEST(ParseScenario, ANormalForceIsGivenOnceAndMustLeaveTheCablesTaut) {
  const std::string both = minimal() +
                           "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\nnormal_force = 1\n"
                           "normal_force_ratio = 0.5\n";
  EXPECT_THAT(error_of(both), HasSubstr(at(both, "normal_force_ratio") +
                                        "timeline.setpoint[0].normal_force_ratio: conflicts with normal_force"));
  // Compression beyond what the lower cable carries along a pitched bar
  // (companion Remark 6): the cable would have to push.
  const std::string pushing =
      minimal() + "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\npitch_deg = 30\nnormal_force = -40\n";
  EXPECT_THAT(error_of(pushing), HasSubstr(at(pushing, "normal_force = -40") + "timeline.setpoint[0].normal_force"));
  EXPECT_THAT(error_of(pushing), HasSubstr("would need a tension of -"));
  const std::string infinite =
      minimal() + "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\nnormal_force = 1e6\n";
  EXPECT_THAT(error_of(infinite), HasSubstr("a finite normal force of at most 1e+05 N"));
}

TEST(ParseScenario, TheRunStartsAtTheFirstSetpointsEquilibriumWithItsNormalForce) {
  // Companion eq. 23c: tilted cables, thrust along u_i,gamma.
  const Scenario s = parse(minimal() + "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\nnormal_force = 6\n");
  const PoseSetpoint& sp = s.setpoints[0].setpoint;
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_EQ(s.initial.cable_direction[i], equilibrium_cable(s.model, i, sp).n_W);
    EXPECT_EQ(s.initial.thrust_direction[i], equilibrium_input(s.model, i, sp).normalized());
    EXPECT_GT(std::abs(s.initial.cable_direction[i](0)), 0.05) << "tilted along the bar";
  }
  const InitialState start = initial_state(s);
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_LT((start.x.p_vehicle(i) - vehicle_target_position(s.model, sp, i)).norm(), 1e-12);
  }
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

TEST(ParseScenario, EmptyTimelineHasTheDefaultSetpoint) {
  const Scenario s = parse(minimal() + "[timeline]\n");
  ASSERT_EQ(s.setpoints.size(), 1u);
  EXPECT_EQ(s.setpoints[0].sequence, 1u);
  EXPECT_EQ(s.setpoints[0].time, 0.0);
  EXPECT_EQ(s.setpoints[0].setpoint.p_W, Vector3::Zero());
  EXPECT_EQ(s.setpoints[0].setpoint.yaw, 0.0);
}

TEST(ParseScenarioErrors, FirstSetpointMustBeAtTimeZero) {
  const std::string text = minimal() +
                           "[[timeline.setpoint]]\ntime = 3.0\nposition = [0, 0, 1]\n\n"
                           "[[timeline.setpoint]]\ntime = 1.5\nposition = [0, 0, 1]\n";
  EXPECT_THAT(error_of(text),
              HasSubstr(at(text, "[[timeline.setpoint]]") + "timeline.setpoint: the earliest "
                                                            "setpoint is at time = 1.5 s: expected one at time = 0"));
}

TEST(ParseScenarioErrors, SetpointValues) {
  const std::string head = minimal() + "[[timeline.setpoint]]\n";
  struct Case {
    std::string body, at_line, message;
  };
  const Case cases[] = {
      // The limits of core/sim/event_limits.hpp, which the agents apply on the wire.
      {"time = 0\nposition = [0, 0, 1]\npitch_deg = 90\n", "pitch_deg",
       "timeline.setpoint[0].pitch_deg = 90 is invalid: expected |pitch| <= 1.484 rad, 85 deg (pitch 1.571 rad)"},
      {"time = 0\nposition = [0, 0, 1]\npitch_deg = -90.0\n", "pitch_deg",
       "timeline.setpoint[0].pitch_deg = -90.0 is invalid: expected |pitch| <= 1.484 rad, 85 deg (pitch -1.571 rad)"},
      {"time = 0\nposition = [0, 0, 1]\npitch_deg = 89.99999\n", "pitch_deg",
       "timeline.setpoint[0].pitch_deg = 89.99999 is invalid: expected |pitch| <= 1.484 rad, 85 deg"},
      {"time = 0\nposition = [1500, 0, 0.4]\n", "position",
       "timeline.setpoint[0].position = [1500, 0, 0.4] is invalid: expected within 1000 m (position 1500 m from the "
       "origin)"},
      {"time = 0\nposition = [1e308, 0, 0.4]\n", "position",
       "timeline.setpoint[0].position = [1e+308, 0, 0.4] is invalid: expected within 1000 m"},
      {"time = 1e308\nposition = [0, 0, 1]\n", "time = 1e308",
       "timeline.setpoint[0].time = 1e+308 is invalid: expected a time within the run, 0 to 20 s (time 1e+308 s)"},
      {"time = 0\nposition = [0, 0, 1]\nyaw_deg = inf\n", "yaw_deg",
       "timeline.setpoint[0].yaw_deg = inf is invalid: expected a finite number"},
      {"time = -1\nposition = [0, 0, 1]\n", "time = -1",
       "timeline.setpoint[0].time = -1 is invalid: expected a finite number >= 0"},
      {"time = 0\nposition = [0, 1]\n", "position",
       "timeline.setpoint[0].position = [0, 1] is invalid: expected an array of 3 finite numbers"},
      {"time = 0\nposition = [0, 1, nan]\n", "position", "timeline.setpoint[0].position = "},
      {"time = 0\n", "[[timeline.setpoint]]",
       "missing required key timeline.setpoint[0].position (expected an array of 3 finite numbers"},
      {"position = [0, 0, 1]\n", "[[timeline.setpoint]]",
       "missing required key timeline.setpoint[0].time (expected a finite number >= 0)"},
      {"time = 0\nposition = [0, 0, 1]\nyaw_dg = 1.0\n", "yaw_dg",
       "unknown key timeline.setpoint[0].yaw_dg in [timeline.setpoint[0]]; did you mean 'yaw_deg'?"},
      {"time = 0\nposition = [0, 0, 1]\nyaw = 1.0\n", "yaw =",
       "unknown key timeline.setpoint[0].yaw in [timeline.setpoint[0]]; valid keys here: label, normal_force, "
       "normal_force_ratio, offset, pitch_deg, pitch_offset_deg, position, time, yaw_deg, yaw_offset_deg"},
  };
  for (const Case& c : cases) {
    const std::string text = head + c.body;
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.at_line) + c.message)) << c.body;
  }
}

TEST(ParseScenario, RelativeSetpointsAccumulateInTimeOrder) {
  // In file order 15 s, 0 s, 5 s, 10 s: each offset is added to the setpoint before it in time.
  const Scenario s = parse(minimal() +
                           "[[timeline.setpoint]]\ntime = 15\nyaw_offset_deg = -90\npitch_offset_deg = 5\n\n"
                           "[[timeline.setpoint]]\ntime = 0\nposition = [1, 2, 3]\nyaw_deg = 90\npitch_deg = 10\n\n"
                           "[[timeline.setpoint]]\ntime = 5\noffset = [0.5, 0, -1]\nlabel = \"move\"\n\n"
                           "[[timeline.setpoint]]\ntime = 10\noffset = [0, 1, 0]\nyaw_deg = 0\n");
  ASSERT_EQ(s.setpoints.size(), 4u);
  const PoseSetpoint& p0 = s.setpoints[0].setpoint;
  const PoseSetpoint& p1 = s.setpoints[1].setpoint;
  const PoseSetpoint& p2 = s.setpoints[2].setpoint;
  const PoseSetpoint& p3 = s.setpoints[3].setpoint;
  EXPECT_EQ(p0.p_W, Vector3(1, 2, 3));
  EXPECT_EQ(p1.p_W, Vector3(1.5, 2, 2));
  EXPECT_EQ(s.setpoints[1].label, "move");
  EXPECT_EQ(p1.yaw, p0.yaw);  // a relative setpoint keeps what it does not give
  EXPECT_EQ(p1.pitch, p0.pitch);
  EXPECT_EQ(p2.p_W, Vector3(1.5, 3, 2));
  EXPECT_EQ(p2.yaw, 0.0);  // an absolute key in a relative setpoint
  EXPECT_EQ(p2.pitch, p0.pitch);
  EXPECT_EQ(p3.p_W, p2.p_W);
  EXPECT_DOUBLE_EQ(p3.yaw, -90 * kDeg);
  EXPECT_DOUBLE_EQ(p3.pitch, 15 * kDeg);
  // Equal times: relative to the entry before it in the file.
  const Scenario tied = parse(minimal() +
                              "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\n\n"
                              "[[timeline.setpoint]]\ntime = 5\nposition = [2, 0, 1]\n\n"
                              "[[timeline.setpoint]]\ntime = 5\noffset = [0, 0, 1]\n");
  EXPECT_EQ(tied.setpoints[2].setpoint.p_W, Vector3(2, 0, 2));
}

TEST(ParseScenarioErrors, RelativeSetpoints) {
  const std::string head =
      minimal() + "[[timeline.setpoint]]\ntime = 0\nposition = [0, 0, 1]\n\n[[timeline.setpoint]]\n";
  struct Case {
    std::string body, at_line, message;
  };
  const Case cases[] = {
      {"time = 1\nposition = [0, 0, 1]\noffset = [1, 0, 0]\n", "offset",
       "timeline.setpoint[1].offset: conflicts with position: give position (absolute) or offset (relative to the "
       "setpoint before), not both"},
      {"time = 1\nyaw_deg = 0\nyaw_offset_deg = 10\n", "yaw_offset_deg",
       "timeline.setpoint[1].yaw_offset_deg: conflicts with yaw_deg: give yaw_deg (absolute) or yaw_offset_deg "
       "(relative to the setpoint before), not both"},
      {"time = 1\npitch_deg = 0\npitch_offset_deg = 10\n", "pitch_offset_deg",
       "timeline.setpoint[1].pitch_offset_deg: conflicts with pitch_deg"},
      // The limits apply to the resulting setpoint, at the key that gave it.
      {"time = 1\noffset = [1500, 0, 0]\n", "offset",
       "timeline.setpoint[1].offset = [1500, 0, 0] is invalid: expected within 1000 m (position 1500 m from the "
       "origin)"},
      {"time = 1\npitch_offset_deg = 90\n", "pitch_offset_deg",
       "timeline.setpoint[1].pitch_offset_deg = 90 is invalid: expected |pitch| <= 1.484 rad, 85 deg"},
      {"time = 1\noffset = [0, 1]\n", "offset",
       "timeline.setpoint[1].offset = [0, 1] is invalid: expected an array of 3 finite numbers"},
      {"time = 1\noffset = [0, 0, 1]\nyaw_ofset_deg = 1\n", "yaw_ofset_deg",
       "unknown key timeline.setpoint[1].yaw_ofset_deg in [timeline.setpoint[1]]; did you mean 'yaw_offset_deg'?"},
  };
  for (const Case& c : cases) {
    const std::string text = head + c.body;
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.at_line) + c.message)) << c.body;
  }
  // The earliest setpoint has none before it: [initial] defaults to it, so it is absolute.
  const std::string first = minimal() +
                            "[[timeline.setpoint]]\ntime = 4\nposition = [0, 0, 1]\n\n"
                            "[[timeline.setpoint]]\ntime = 0\nyaw_offset_deg = 30\n";
  EXPECT_THAT(error_of(first), HasSubstr(at(first, "yaw_offset_deg") +
                                         "timeline.setpoint[1].yaw_offset_deg: the earliest setpoint has no setpoint "
                                         "before it to be relative to: give yaw_deg"));
}

// ---------------------------------------------------------------- timeline: disturbances

TEST(ParseScenario, Disturbances) {
  const Scenario s = parse(minimal() +
                           "[[timeline.disturbance]]\ntime = 2.0\nduration = 0.1\ntarget = \"bar\"\n"
                           "force = [1, 2, 3]\nbar_offset = -0.5\n\n"
                           "[[timeline.disturbance]]\ntime = 1.0\nduration = 0.2\ntarget = \"vehicle1\"\n"
                           "force = [0, 10, 0]\n\n"
                           "[[timeline.disturbance]]\ntime = 1.5\nduration = 0.3\ntarget = \"vehicle2\"\n"
                           "force = [0, 0, -5]\n\n"
                           "[[timeline.disturbance]]\ntime = 3\nduration = 1\ntarget = \"bar\"\nforce = [1, 0, 0]\n");
  ASSERT_EQ(s.disturbances.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(s.disturbances[k].sequence, k + 1);  // numbered in time order
  EXPECT_EQ(s.disturbances[0].time, 1.0);
  EXPECT_EQ(s.disturbances[0].duration, 0.2);
  EXPECT_EQ(s.disturbances[0].target, DisturbanceTarget::kVehicle1);
  EXPECT_EQ(s.disturbances[0].force, Vector3(0.0, 10.0, 0.0));
  EXPECT_EQ(s.disturbances[0].bar_offset, 0.0);
  EXPECT_EQ(s.disturbances[1].target, DisturbanceTarget::kVehicle2);
  EXPECT_EQ(s.disturbances[1].force, Vector3(0.0, 0.0, -5.0));
  EXPECT_EQ(s.disturbances[2].time, 2.0);
  EXPECT_EQ(s.disturbances[2].target, DisturbanceTarget::kBar);
  EXPECT_EQ(s.disturbances[2].force, Vector3(1.0, 2.0, 3.0));
  EXPECT_EQ(s.disturbances[2].bar_offset, -0.5);
  EXPECT_EQ(s.disturbances[3].bar_offset, 0.0);  // default
  // The setpoint default is unaffected.
  ASSERT_EQ(s.setpoints.size(), 1u);
  EXPECT_EQ(s.setpoints[0].setpoint.p_W, Vector3::Zero());
}

TEST(ParseScenarioErrors, EachKindOfEventHasALimitAtAnyInstants) {
  const auto with = [](std::size_t setpoints, std::size_t disturbances) {
    std::string text = minimal();
    for (std::size_t k = 0; k < setpoints; ++k) {
      text += fmt::format("[[timeline.setpoint]]\ntime = {}\nposition = [0, 0, 0.5]\n", k == 0 ? 0.0 : 1.0);
    }
    for (std::size_t k = 0; k < disturbances; ++k) {
      text += "[[timeline.disturbance]]\ntime = 1.0\nduration = 0.1\ntarget = \"bar\"\nforce = [0, 0.001, 0]\n";
    }
    return text;
  };
  // The first setpoint at t = 0, every other event at t = 1 s.
  const Scenario at_the_limit = parse_scenario(with(kMaxEventsOfAKind, kMaxEventsOfAKind), "limit.toml");
  EXPECT_EQ(at_the_limit.setpoints.size(), kMaxEventsOfAKind);
  EXPECT_EQ(at_the_limit.disturbances.size(), kMaxEventsOfAKind);
  EXPECT_EQ(at_the_limit.disturbances.back().sequence, kMaxEventsOfAKind);
  EXPECT_THAT(error_of(with(1, kMaxEventsOfAKind + 1)),
              HasSubstr("timeline.disturbance: 10001 disturbances: expected at most 10000 (a run's limit on each kind "
                        "of event)"));
  EXPECT_THAT(error_of(with(kMaxEventsOfAKind + 1, 0)),
              HasSubstr("timeline.setpoint: 10001 setpoints: expected at most 10000"));
}

TEST(ParseScenarioErrors, DisturbanceValues) {
  const std::string head = minimal() + "[[timeline.disturbance]]\ntime = 1.0\nduration = 0.2\n";
  struct Case {
    std::string body, at_line, message;
  };
  const Case cases[] = {
      {"target = \"vehicle3\"\nforce = [0, 1, 0]\n", "target",
       "timeline.disturbance[0].target = \"vehicle3\" is invalid: expected one of \"bar\", \"vehicle1\", "
       "\"vehicle2\""},
      {"target = 1\nforce = [0, 1, 0]\n", "target",
       "timeline.disturbance[0].target = 1 is invalid: expected one of \"bar\", \"vehicle1\", \"vehicle2\""},
      {"target = \"vehicle1\"\nforce = [0, 1, 0]\nbar_offset = 0.5\n", "bar_offset",
       "timeline.disturbance[0].bar_offset: only a disturbance with target = \"bar\" has a bar_offset"},
      {"target = \"vehicle2\"\nforce = [0, 1, 0]\nbar_offset = 0.0\n", "bar_offset",
       "timeline.disturbance[0].bar_offset: only a disturbance with target = \"bar\" has a bar_offset"},
      {"target = \"bar\"\n", "[[timeline.disturbance]]",
       "missing required key timeline.disturbance[0].force (expected an array of 3 finite numbers"},
      {"force = [0, 1, 0]\n", "[[timeline.disturbance]]",
       "missing required key timeline.disturbance[0].target (expected one of \"bar\", \"vehicle1\", \"vehicle2\")"},
      {"target = \"bar\"\nforce = [0, 1, 0]\nbar_ofset = 0.5\n", "bar_ofset",
       "unknown key timeline.disturbance[0].bar_ofset in [timeline.disturbance[0]]; did you mean 'bar_offset'?"},
  };
  for (const Case& c : cases) {
    const std::string text = head + c.body;
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.at_line) + c.message)) << c.body;
  }
  const std::string zero = minimal() +
                           "[[timeline.disturbance]]\ntime = 1.0\nduration = 0\ntarget = \"bar\"\n"
                           "force = [0, 1, 0]\n";
  EXPECT_THAT(error_of(zero), HasSubstr(at(zero, "duration = 0") + "timeline.disturbance[0].duration = 0 is invalid: "
                                                                   "expected a finite number > 0"));
  // The limits of core/sim/event_limits.hpp, which the plant applies on the wire.
  const std::string huge = head + "target = \"bar\"\nforce = [1e308, 0, 0]\n";
  EXPECT_THAT(error_of(huge), HasSubstr(at(huge, "force") + "timeline.disturbance[0].force = [1e+308, 0, 0] is "
                                                            "invalid: expected at most 1e+05 N (|force| 1e+308 N)"));
  const std::string late = minimal() +
                           "[[timeline.disturbance]]\ntime = 25.0\nduration = 0.2\ntarget = \"bar\"\n"
                           "force = [0, 1, 0]\n";
  EXPECT_THAT(error_of(late),
              HasSubstr(at(late, "time = 25") + "timeline.disturbance[0].time = 25.0 is invalid: "
                                                "expected a time within the run, 0 to 20 s (time 25 s)"));
}

// ---------------------------------------------------------------- [initial]

TEST(ParseScenario, InitialCondition) {
  const Scenario s = parse(minimal() +
                           "[initial]\nbar_position = [1, 2, 3]\nbar_yaw_deg = 30\nbar_pitch_deg = 10\n"
                           "bar_velocity = [0.1, 0.2, 0.3]\nbar_angular_velocity = [0, 0, 0.5]\n\n"
                           "[[initial.vehicle]]\nid = 2\ncable_direction = [0, 2, 2]\nvelocity = [1, 0, 0]\n"
                           "thrust_direction = [0, 0, 3]\nintegral = -0.25\n");
  const InitialCondition& c = s.initial;
  EXPECT_EQ(c.bar_position, Vector3(1.0, 2.0, 3.0));
  EXPECT_DOUBLE_EQ(c.bar_yaw, 30.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.bar_pitch, 10.0 * kDeg);
  EXPECT_EQ(c.bar_velocity, Vector3(0.1, 0.2, 0.3));
  EXPECT_EQ(c.bar_angular_velocity, Vector3(0.0, 0.0, 0.5));
  EXPECT_EQ(c.cable_direction[0], kE3);
  expect_near(c.cable_direction[1], Vector3(0.0, std::sqrt(0.5), std::sqrt(0.5)), 1e-15);  // normalised
  EXPECT_FALSE(c.vehicle_velocity[0].has_value());
  ASSERT_TRUE(c.vehicle_velocity[1].has_value());
  EXPECT_EQ(*c.vehicle_velocity[1], Vector3(1.0, 0.0, 0.0));
  EXPECT_EQ(c.thrust_direction[1], kE3);  // normalised
  EXPECT_EQ(c.integral[0], 0.0);
  EXPECT_EQ(c.integral[1], -0.25);
}

TEST(ParseScenarioErrors, InitialValues) {
  const std::string head = minimal() + "[[initial.vehicle]]\nid = 1\n";
  struct Case {
    std::string body, at_line, message;
  };
  const Case cases[] = {
      {"cable_direction = [0, 0, -1]\n", "cable_direction",
       "initial.vehicle[0].cable_direction = [0, 0, -1] is invalid: expected a direction pointing up (z > 0)"},
      {"cable_direction = [1, 0, 0]\n", "cable_direction",
       "initial.vehicle[0].cable_direction = [1, 0, 0] is invalid: expected a direction pointing up (z > 0)"},
      {"cable_direction = [0, 0, 0]\n", "cable_direction",
       "initial.vehicle[0].cable_direction = [0, 0, 0] is invalid: expected a non-zero direction"},
      {"thrust_direction = [0, 0, 0]\n", "thrust_direction",
       "initial.vehicle[0].thrust_direction = [0, 0, 0] is invalid: expected a non-zero direction"},
      {"velocity = [0, 0]\n", "velocity",
       "initial.vehicle[0].velocity = [0, 0] is invalid: expected an array of 3 finite numbers"},
      {"integral = nan\n", "integral", "initial.vehicle[0].integral = nan is invalid: expected a finite number"},
      {"integrl = 1.0\n", "integrl",
       "unknown key initial.vehicle[0].integrl in [initial.vehicle[0]]; did you mean 'integral'?"},
  };
  for (const Case& c : cases) {
    const std::string text = head + c.body;
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.at_line) + c.message)) << c.body;
  }
  const std::string pitch = minimal() + "[initial]\nbar_pitch_deg = 90\n";
  EXPECT_THAT(error_of(pitch), HasSubstr(at(pitch, "bar_pitch_deg") + "initial.bar_pitch_deg = 90 is invalid: "
                                                                      "expected a number in (-90, 90)"));
  const std::string key = minimal() + "[initial]\nbar_yaw_dg = 10\n";
  EXPECT_THAT(error_of(key), HasSubstr("unknown key initial.bar_yaw_dg in [initial]; did you mean 'bar_yaw_deg'?"));
}

// Parser oddity (see the report): render() prints a boolean as 1/0 and a
// whole float without its decimal point, so the message shows a value that
// looks valid ("substeps = 2 is invalid: expected an integer").
TEST(ParseScenarioErrors, WrongTypeRendersTheValueAsWritten) {
  EXPECT_THAT(error_of(replace(minimal(), "kd_z = 2.5", "kd_z = true")), HasSubstr("control.kd_z = true is invalid"));
  EXPECT_THAT(error_of(minimal() + "[simulation]\nsubsteps = 2.0\n"),
              HasSubstr("simulation.substeps = 2.0 is invalid"));
}

// Parser oddity (see the report): "velocity" is read only when present, so a
// misspelling of it is answered with a list of valid keys that omits it.
TEST(ParseScenarioErrors, MisspeltVehicleVelocitySuggestsVelocity) {
  const std::string text = minimal() + "[[initial.vehicle]]\nid = 1\nvelocty = [0, 0, 0]\n";
  EXPECT_THAT(error_of(text), HasSubstr("velocity"));
}

// ---------------------------------------------------------------- initial_state()

TEST(InitialState, DefaultIsTheSetpointWithVerticalCables) {
  const Scenario s = parse(minimal() + "[[timeline.setpoint]]\ntime = 0\nposition = [0.4, -0.5, 1.0]\nyaw_deg = 90\n");
  const InitialState x0 = initial_state(s);
  EXPECT_LT(constraint_residual(s.model, x0.x), 1e-12);
  expect_near(x0.x.p(), Vector3(0.4, -0.5, 1.0), 1e-12);
  expect_near(x0.x.n(), Vector3(0.0, 1.0, 0.0), 1e-12);
  for (int i = 0; i < kVehicles; ++i) {
    // p_i = p + d_i n + l_i e3
    expect_near(x0.x.p_vehicle(i), x0.x.p() + s.model.d(i) * x0.x.n() + s.model.l(i) * kE3, 1e-12);
    expect_near(x0.x.v_vehicle(i), Vector3::Zero(), 1e-12);
    EXPECT_EQ(x0.r[i], kE3);
    EXPECT_EQ(x0.xi[i], 0.0);
  }
  expect_near(x0.x.v(), Vector3::Zero(), 1e-12);
  expect_near(x0.x.w(), Vector3::Zero(), 1e-12);
}

TEST(InitialState, HonoursCableDirectionsYawAndPitch) {
  const Scenario s = parse(minimal() +
                           "[initial]\nbar_position = [0.3, -0.2, 0.9]\nbar_yaw_deg = 35\nbar_pitch_deg = -12\n"
                           "bar_velocity = [0.1, -0.2, 0.05]\nbar_angular_velocity = [0.3, -0.1, 0.4]\n\n"
                           "[[initial.vehicle]]\nid = 1\ncable_direction = [0.2, -0.1, 1.0]\n"
                           "thrust_direction = [0.1, 0.0, 1.0]\nintegral = 0.3\n\n"
                           "[[initial.vehicle]]\nid = 2\ncable_direction = [-0.3, 0.25, 0.9]\nintegral = -0.1\n");
  const InitialState x0 = initial_state(s);
  const Model& m = s.model;
  EXPECT_LT(constraint_residual(m, x0.x), 1e-12);
  expect_near(x0.x.p(), Vector3(0.3, -0.2, 0.9), 1e-12);
  expect_near(x0.x.n(), bar_direction(35.0 * kDeg, -12.0 * kDeg), 1e-12);
  const Vector3 directions[] = {Vector3(0.2, -0.1, 1.0).normalized(), Vector3(-0.3, 0.25, 0.9).normalized()};
  for (int i = 0; i < kVehicles; ++i) {
    // n_i = (p_i - (p + d_i n)) / l_i
    const Vector3 n_i = (x0.x.p_vehicle(i) - (x0.x.p() + m.d(i) * x0.x.n())) / m.l(i);
    expect_near(n_i, directions[i], 1e-12);
  }
  // The component of the angular velocity along the bar is dropped; the rest is kept.
  EXPECT_LT(std::abs(x0.x.n().dot(x0.x.w())), 1e-12);
  const Vector3 w = Vector3(0.3, -0.1, 0.4);
  expect_near(x0.x.w(), w - x0.x.n() * x0.x.n().dot(w), 1e-12);
  expect_near(x0.x.v(), Vector3(0.1, -0.2, 0.05), 1e-12);
  // Default vehicle velocities: those of the attachment points.
  for (int i = 0; i < kVehicles; ++i) {
    expect_near(x0.x.v_vehicle(i), x0.x.v() + m.d(i) * cross<double>(x0.x.w(), x0.x.n()), 1e-12);
  }
  expect_near(x0.r[0], Vector3(0.1, 0.0, 1.0).normalized(), 1e-15);
  EXPECT_NEAR(x0.r[0].norm(), 1.0, 1e-15);
  EXPECT_EQ(x0.r[1], kE3);
  EXPECT_EQ(x0.xi[0], 0.3);
  EXPECT_EQ(x0.xi[1], -0.1);
}

TEST(InitialState, InconsistentVehicleVelocityIsProjected) {
  const Scenario s = parse(minimal() +
                           "[[initial.vehicle]]\nid = 1\ncable_direction = [0.3, 0.0, 1.0]\n"
                           "velocity = [2.0, 0.0, 1.0]\n");
  ASSERT_TRUE(s.initial.vehicle_velocity[0].has_value());
  const InitialState x0 = initial_state(s);
  EXPECT_LT(constraint_residual(s.model, x0.x), 1e-12);
  // Positions are consistent as given and stay put.
  const Vector3 n_1 = (x0.x.p_vehicle(0) - (x0.x.p() + s.model.d(0) * x0.x.n())) / s.model.l(0);
  expect_near(n_1, Vector3(0.3, 0.0, 1.0).normalized(), 1e-12);
}

TEST(InitialState, ConsistentVehicleVelocityIsKept) {
  // A velocity orthogonal to the cable (and the bar at rest) satisfies e_i' rho_i = 0.
  const Scenario s = parse(minimal() + "[[initial.vehicle]]\nid = 2\nvelocity = [0.0, 0.7, 0.0]\n");
  const InitialState x0 = initial_state(s);
  EXPECT_LT(constraint_residual(s.model, x0.x), 1e-12);
  expect_near(x0.x.v_vehicle(1), Vector3(0.0, 0.7, 0.0), 1e-12);
  expect_near(x0.x.v_vehicle(0), Vector3::Zero(), 1e-12);
}

TEST(ScenarioDocs, ListEveryGainAndSaturationKeyOnce) {
  // docs/scenario.md has a table row "| `key` | unit | ..." for every key the
  // parser reads from the gain and saturation tables (core/control).
  std::ifstream in(BARSIM_SOURCE_DIR "/docs/scenario.md");
  ASSERT_TRUE(in);
  // key -> the unit column of each row naming it ("1/s²" written as "1/s^2")
  std::map<std::string, std::vector<std::string>> units;
  const std::regex row(R"(^\| ((?:`[a-z_]+`(?:, )?)+) \| ([^|]*) \|)"), key("`([a-z_]+)`");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    std::string unit = std::regex_replace(std::regex_replace(m[2].str(), std::regex("²"), "^2"), std::regex("³"), "^3");
    const std::string keys = m[1];
    for (auto k = std::sregex_iterator(keys.begin(), keys.end(), key); k != std::sregex_iterator(); ++k) {
      units[(*k)[1]].push_back(unit);
    }
  }
  for (const auto& k : kBaseGainKeys) EXPECT_TRUE(units.contains(std::string(k.key))) << k.key;
  for (const auto& k : kVehicleGainKeys) {
    ASSERT_TRUE(units.contains(std::string(k.key))) << k.key;
    EXPECT_NE(std::find(units[std::string(k.key)].begin(), units[std::string(k.key)].end(), std::string(k.unit)),
              units[std::string(k.key)].end())
        << k.key << " documented without its unit " << k.unit;
  }
  for (const auto& c : kSaturationChannels) EXPECT_TRUE(units.contains(std::string(c.key))) << c.key;
}

}  // namespace
}  // namespace barsim
