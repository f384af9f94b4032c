// Unit tests for the [sensing] table of a scenario file, each vehicle's
// `sensing` sub-table, and [scenario] seed.
#include "core/scenario/scenario_reader.hpp"
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

/// minimal() with vehicle 2's [[world.vehicle]] entry given `extra` lines.
std::string with_vehicle2(const std::string& extra) {
  return replace(minimal(), "attachment = -1.0\n", "attachment = -1.0\n" + extra);
}

TEST(ParseScenario, NoSensingIsExact) {
  const Scenario s = parse(minimal());
  EXPECT_TRUE(s.simulation.sensing[0].exact());
  EXPECT_TRUE(s.simulation.sensing[1].exact());
  EXPECT_FALSE(s.simulation.sensed());
  EXPECT_FALSE(parse(minimal() + "[sensing]\nrate = 100\nlatency = 0\n").simulation.sensed())
      << "the defaults given explicitly are still exact";
}

TEST(ParseScenario, SensingKeysReachBothVehicles) {
  const Scenario s = parse(minimal() +
                           "[sensing]\nrate = 25\nlatency = 0.03\nposition_noise = 0.01\nangle_noise = 0.002\n"
                           "velocity_noise = 0.05\nangular_rate_noise = 0.04\nposition_bias = [0.1, 0.2, 0.3]\n"
                           "angle_bias = 0.01\nestimator = \"kalman\"\nprocess_noise = 2.5\n");
  for (const SensingSettings& v : s.simulation.sensing) {
    EXPECT_EQ(v.period_steps, 4);
    EXPECT_EQ(v.latency_steps, 3);
    EXPECT_EQ(v.position_noise, 0.01);
    EXPECT_EQ(v.angle_noise, 0.002);
    EXPECT_EQ(v.velocity_noise, 0.05);
    EXPECT_EQ(v.angular_rate_noise, 0.04);
    EXPECT_EQ(v.position_bias, Vector3(0.1, 0.2, 0.3));
    EXPECT_EQ(v.angle_bias, 0.01);
    EXPECT_EQ(v.estimator, RateEstimator::kKalman);
    EXPECT_EQ(v.process_noise, 2.5);
  }
  EXPECT_TRUE(s.simulation.sensed());
  EXPECT_EQ(parse(minimal() + "[sensing]\nestimator = \"finite_difference\"\n").simulation.sensing[1].estimator,
            RateEstimator::kFiniteDifference);
}

TEST(ParseScenario, AVehiclesSensingTableOverridesTheSharedOne) {
  const Scenario s = parse(with_vehicle2("sensing = { latency = 0.02, position_noise = 0.1 }\n") +
                           "[sensing]\nrate = 50\nposition_noise = 0.01\n");
  EXPECT_EQ(s.simulation.sensing[0].period_steps, 2);
  EXPECT_EQ(s.simulation.sensing[0].latency_steps, 0);
  EXPECT_EQ(s.simulation.sensing[0].position_noise, 0.01);
  EXPECT_EQ(s.simulation.sensing[1].period_steps, 2) << "what it does not give is [sensing]'s";
  EXPECT_EQ(s.simulation.sensing[1].latency_steps, 2);
  EXPECT_EQ(s.simulation.sensing[1].position_noise, 0.1);
  // The same as a sub-table after the entry; the other vehicle stays exact without [sensing].
  const Scenario t = parse(with_vehicle2("\n[world.vehicle.sensing]\nlatency = 0.05\n"));
  EXPECT_TRUE(t.simulation.sensing[0].exact());
  EXPECT_EQ(t.simulation.sensing[1].latency_steps, 5);
}

TEST(ParseScenario, SeedComesFromTheScenarioTableOrTheCommandLine) {
  EXPECT_EQ(parse(minimal()).simulation.seed, 0u);
  EXPECT_EQ(parse("[scenario]\nseed = 42\n" + minimal()).simulation.seed, 42u);
  ScenarioSpec spec = read_scenario_text("[scenario]\nseed = 42\n" + minimal(), "test.toml");
  override_seed(spec, 7);
  EXPECT_EQ(compile_scenario(spec).simulation.seed, 7u);
  EXPECT_THAT([&] { override_seed(spec, kMaxSeed + 1); },
              ThrowsMessage<ScenarioError>(HasSubstr("--seed 9223372036854775808: expected an integer in [0, ")));
}

TEST(ParseScenarioErrors, SensingRefusalsNameTheNearestValidValues) {
  struct Case {
    std::string table, message;
  };
  const std::vector<Case> cases{
      {"rate = 30",
       "sensing.rate: rate 30 Hz does not divide the control rate 100 Hz (control_period 0.01 s): use "
       "33.3333 or 25 (the control rate / 3 or / 4)"},
      {"rate = 150",
       "sensing.rate: rate 150 Hz is above the control rate 100 Hz (control_period 0.01 s): use 100 Hz "
       "or a divisor of it"},
      {"rate = 0", "sensing.rate = 0 is invalid: expected a finite number > 0"},
      {"latency = 0.015",
       "sensing.latency: latency 0.015 s is not a whole number of control periods (0.01 s): use 0.01 or 0.02"},
      {"latency = 0.004", "use 0 or 0.01"},
      {"latency = 2000", "sensing.latency = 2000 is invalid: expected at most 100000 control periods (1000 s"},
      {"latency = -0.01", "sensing.latency = -0.01 is invalid"},
      {"position_noise = -1", "sensing.position_noise = -1 is invalid"},
      {"process_noise = 0", "sensing.process_noise = 0 is invalid: expected a finite number > 0"},
      {"estimator = \"ekf\"",
       "sensing.estimator = \"ekf\" is invalid: expected one of \"none\", \"finite_difference\""},
      {"latncy = 0.01", "unknown key sensing.latncy in [sensing]; did you mean 'latency'?"},
  };
  for (const Case& c : cases) {
    const std::string text = minimal() + "[sensing]\n" + c.table + "\n";
    EXPECT_THAT(error_of(text), HasSubstr(c.message)) << c.table;
  }
  EXPECT_THAT(error_of(with_vehicle2("sensing = { rate = 40 }\n")),
              HasSubstr("world.vehicle[1].sensing.rate: rate 40 Hz does not divide the control rate 100 Hz"));
  EXPECT_THAT(error_of("[scenario]\nseed = -1\n" + minimal()), HasSubstr("scenario.seed = -1 is invalid"));
  EXPECT_THAT(error_of("[simulation]\ncontrol_period = 0.004\n" + minimal() + "[sensing]\nrate = 100\n"),
              HasSubstr("rate 100 Hz does not divide the control rate 250 Hz (control_period 0.004 s): use 125 or "
                        "83.3333"));
}

}  // namespace
}  // namespace barsim
