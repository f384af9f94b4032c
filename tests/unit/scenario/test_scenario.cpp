// Unit tests for core/scenario/scenario: the minimal file and its documented
// defaults, the shipped scenarios, load_scenario() and the docs' key tables
// (docs/scenario.md). The other topics: test_scenario_*.cpp.
#include "core/scenario/scenario_reader.hpp"
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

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

// A compiled scenario is a value nothing changes: every member const, so
// that it cannot be assigned to, only copied.
static_assert(std::is_const_v<decltype(Scenario::model)> && std::is_const_v<decltype(Scenario::control)> &&
              std::is_const_v<decltype(Scenario::simulation)> && std::is_const_v<decltype(Scenario::setpoints)>);
static_assert(!std::is_copy_assignable_v<Scenario> && std::is_copy_constructible_v<Scenario>);

TEST(CompileScenario, KeepsWhatTheSpecSaysAndDesignsItsControllers) {
  const std::string text =
      minimal() + "[simulation]\nduration = 7\n[[timeline.setpoint]]\ntime = 0\nposition = [1, 2, 3]\n";
  const ScenarioSpec spec = read_scenario_text(text, "test.toml");
  const Scenario s = compile_scenario(spec);
  EXPECT_EQ(s.simulation.duration, 7.0);
  EXPECT_EQ(s.setpoints.front().setpoint.p_W, Vector3(1, 2, 3));
  EXPECT_EQ(s.digest, spec.digest);
  EXPECT_EQ(s.control.mode, GainMode::kDesigned);
  const std::array<ControllerParameters, kVehicles> designed =
      designed_controllers(spec.model, spec.control.base, spec.control.saturation, 0.5, {2.22, 3.53});
  for (int i = 0; i < kVehicles; ++i) expect_gains_eq(s.control.vehicles[i].gains, designed[i].gains);
  EXPECT_EQ(parse(text).control.vehicles[1].gains.kp_x, s.control.vehicles[1].gains.kp_x)
      << "parse_scenario() is read_scenario_text() compiled";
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
