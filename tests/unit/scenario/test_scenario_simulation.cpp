// Unit tests for the [simulation], [analysis] and [verdict] tables of a
// scenario file and the --duration override of its spec.
#include "core/scenario/scenario_reader.hpp"
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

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
  ScenarioSpec s = read_scenario_text(minimal() + "[simulation]\ncontrol_period = 0.01\n", "test.toml");
  override_duration(s, 20000.0);
  EXPECT_EQ(s.simulation.steps(), 2'000'000);
  EXPECT_EQ(compile_scenario(s).simulation.steps(), 2'000'000) << "the compiled scenario has the spec's duration";
  EXPECT_THAT([&] { override_duration(s, 2e7 + 1.0); },
              ThrowsMessage<ScenarioError>(HasSubstr(
                  "--duration 20000001: 20000001 s at a control period of 0.01 s is 2000000100 steps: expected at most "
                  "2e9")));
  EXPECT_THAT([&] { override_duration(s, -1.0); },
              ThrowsMessage<ScenarioError>(HasSubstr("--duration -1: expected a finite duration > 0 s")));
  EXPECT_EQ(s.simulation.steps(), 2'000'000) << "a refused override changes nothing";
}

}  // namespace
}  // namespace barsim
