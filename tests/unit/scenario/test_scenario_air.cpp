// Unit tests for the vehicles' actuator and drag keys, [world.bar]
// drag_per_length and the [wind] table of a scenario file: defaults, values
// reaching the plant, and the messages of bad values.
#include <limits>

#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

/// The minimal file with extra keys in vehicle 1's [[world.vehicle]] entry
/// and in [world.bar].
std::string with_keys(const std::string& vehicle1, const std::string& bar = "") {
  std::string text = minimal();
  text = replace(text, "inertia = 1.2933\n", "inertia = 1.2933\n" + bar);
  return replace(text, "attachment = 1.0\n", "attachment = 1.0\n" + vehicle1);
}

TEST(ParseScenario, AirframesAndWindDefaultToIdealRotorsInStillAir) {
  const PlantSettings p = parse(minimal()).simulation.plant();
  for (int j = 0; j < kVehicles; ++j) {
    EXPECT_EQ(p.actuators[j].max_thrust, std::numeric_limits<double>::infinity());
    EXPECT_EQ(p.actuators[j].time_constant, 0.0);
    EXPECT_FALSE(p.actuators[j].configured());
    EXPECT_EQ(p.drag.vehicle[j].coefficient, 0.0);
    EXPECT_EQ(p.drag.vehicle[j].model, DragModel::kLinear);
  }
  EXPECT_FALSE(p.drag.configured());
  EXPECT_EQ(p.wind.mean, Vector3::Zero());
  EXPECT_EQ(p.wind.gust_intensity, 0.0);
  EXPECT_EQ(p.wind.gust_length, 50.0);
  EXPECT_FALSE(p.wind.configured());
  EXPECT_EQ(parse(minimal() + "[wind]\n").simulation.wind.mean, Vector3::Zero()) << "an empty table";
}

TEST(ParseScenario, AirframeAndWindValuesReachThePlant) {
  std::string text = with_keys("max_thrust = 60\nmotor_time_constant = 0.05\ndrag = 0.3\ndrag_model = \"quadratic\"\n",
                               "length = 2.0\ndrag_per_length = 0.2\n");
  text = replace(text, "attachment = -1.0\n", "attachment = -1.0\ndrag = 0.4\ndrag_model = \"linear\"\n");
  text += "[wind]\nvelocity = [3, -1, 0.5]\ngust_intensity = 1.2\ngust_length = 30\n";
  const PlantSettings p = parse(text).simulation.plant();
  EXPECT_EQ(p.actuators[0].max_thrust, 60.0);
  EXPECT_EQ(p.actuators[0].time_constant, 0.05);
  EXPECT_FALSE(p.actuators[1].configured());
  EXPECT_EQ(p.drag.vehicle[0].coefficient, 0.3);
  EXPECT_EQ(p.drag.vehicle[0].model, DragModel::kQuadratic);
  EXPECT_EQ(p.drag.vehicle[1].coefficient, 0.4);
  EXPECT_EQ(p.drag.vehicle[1].model, DragModel::kLinear);
  EXPECT_EQ(p.drag.bar_per_length, 0.2);
  EXPECT_EQ(p.drag.bar_length, 2.0);
  EXPECT_EQ(p.wind.mean, Vector3(3.0, -1.0, 0.5));
  EXPECT_EQ(p.wind.gust_intensity, 1.2);
  EXPECT_EQ(p.wind.gust_length, 30.0);
}

TEST(ParseScenarioErrors, AirframeValues) {
  struct Case {
    std::string line, message;
  };
  const Case cases[] = {
      {"max_thrust = 0", "world.vehicle[0].max_thrust = 0 is invalid: expected a finite number > 0"},
      {"max_thrust = inf", "world.vehicle[0].max_thrust = inf is invalid: expected a finite number > 0"},
      {"motor_time_constant = -0.01",
       "world.vehicle[0].motor_time_constant = -0.01 is invalid: expected a finite number >= 0"},
      {"drag = -0.1", "world.vehicle[0].drag = -0.1 is invalid: expected a finite number >= 0"},
      {"drag_model = \"cubic\"",
       "world.vehicle[0].drag_model = \"cubic\" is invalid: expected one of \"linear\", \"quadratic\""},
      {"drag_modle = \"linear\"",
       "unknown key world.vehicle[0].drag_modle in [world.vehicle[0]]; did you mean "
       "'drag_model'?"},
  };
  for (const Case& c : cases) {
    const std::string text = with_keys(c.line + "\n");
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.line) + c.message)) << c.line;
  }
}

TEST(ParseScenarioErrors, AThrustBoundBelowAnEquilibriumsThrust) {
  // Vehicle 1 holds 2.22 kg and its share of the 1.48 kg bar: 21.8 + 7.3 = 29.0 N.
  const std::string text = with_keys("max_thrust = 25\n");
  EXPECT_THAT(error_of(text),
              HasSubstr(at(text, "max_thrust") +
                        "world.vehicle[0].max_thrust = 25 is invalid: expected more than the "
                        "29.0376 N vehicle 1 needs to hold setpoint 1's equilibrium (companion eq. 22)"));
  EXPECT_NO_THROW(parse(with_keys("max_thrust = 29.1\n")));
}

TEST(ParseScenarioErrors, BarDragValues) {
  const std::string no_length = with_keys("", "drag_per_length = 0.2\n");
  EXPECT_THAT(error_of(no_length),
              HasSubstr(at(no_length, "drag_per_length") +
                        "world.bar.drag_per_length: needs [world.bar] length: the bar's drag is integrated along its "
                        "length, centred on its centre of mass"));
  const std::string negative = with_keys("", "length = 2.0\ndrag_per_length = -1\n");
  EXPECT_THAT(error_of(negative),
              HasSubstr(at(negative, "drag_per_length") +
                        "world.bar.drag_per_length = -1 is invalid: expected a finite number >= 0"));
  EXPECT_EQ(parse(with_keys("", "drag_per_length = 0\n")).simulation.drag.bar_per_length, 0.0) << "0 needs no length";
}

TEST(ParseScenarioErrors, WindValues) {
  struct Case {
    std::string lines, at_line, message;
  };
  const Case cases[] = {
      {"velocity = [1, 2]", "velocity", "wind.velocity = [1, 2] is invalid: expected an array of 3 finite numbers"},
      {"gust_intensity = -1", "gust_intensity", "wind.gust_intensity = -1 is invalid: expected a finite number >= 0"},
      {"gust_length = 0", "gust_length", "wind.gust_length = 0 is invalid: expected a finite number > 0"},
      {"gust_intensity = 1", "gust_intensity",
       "wind.gust_intensity = 1 is invalid: expected 0 in still air (wind.velocity = [0, 0, 0]): the Dryden filters' "
       "time scale gust_length / V needs a mean wind speed V > 0"},
      {"velocity = [0, 0, 2]\ngust_intensity = 1", "velocity",
       "wind.velocity = [0, 0, 2] is invalid: expected a mean wind with a horizontal part with wind.gust_intensity "
       "> 0 (line "},
      {"velocity = [10, 0, 0]\ngust_intensity = 1\ngust_length = 0.0009", "gust_length",
       "wind.gust_length = 0.0009 is invalid: expected at least |velocity| control_period / 100 = 0.001 m: gusts "
       "that decorrelate within a hundredth of a step are white noise held over it"},
      {"speed = 3", "speed",
       "unknown key wind.speed in [wind]; valid keys here: gust_intensity, gust_length, velocity"},
  };
  for (const Case& c : cases) {
    const std::string text = minimal() + "[wind]\n" + c.lines + "\n";
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.at_line) + c.message)) << c.lines;
  }
  // Gusts in a wind with a horizontal part are fine, and so is a still [wind] with no gusts.
  EXPECT_NO_THROW(parse(minimal() + "[wind]\nvelocity = [0.1, 0, 3]\ngust_intensity = 0.5\n"));
  EXPECT_NO_THROW(parse(minimal() + "[wind]\ngust_intensity = 0\n"));
}

}  // namespace
}  // namespace barsim
