// Unit tests for the [cables] table of a scenario file, [initial]
// cable_extent (a cable slack at the start) and what they do to the initial
// state and the digest.
#include <set>
#include <sstream>

#include "core/scenario/scenario_digest.hpp"
#include "core/scenario/scenario_reader.hpp"
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

// ---------------------------------------------------------------- [cables]

TEST(ParseScenario, CablesDefaultToHybrid) {
  const Scenario s = parse(minimal());
  const CableSettings& c = s.simulation.cables;
  EXPECT_EQ(c.model, CableModel::kHybrid);
  EXPECT_EQ(c.restitution, 0.0);
  EXPECT_EQ(c.min_rebound_speed, 0.05);
  EXPECT_EQ(c.event_tolerance, 1e-13);
  EXPECT_EQ(s.initial.cable_extent, (std::array<double, kVehicles>{1.0, 1.0}));
  EXPECT_EQ(initial_state(s).taut, (std::array<bool, kVehicles>{true, true}));
  EXPECT_EQ(parse(minimal() + "[cables]\n").simulation.cables.model, CableModel::kHybrid) << "an empty table";
}

TEST(ParseScenario, CablesValuesReachThePlant) {
  const Scenario s = parse(minimal() +
                           "[cables]\nmodel = \"rigid\"\nrestitution = 0.5\nmin_rebound_speed = 0.02\n"
                           "event_tolerance = 1e-9\n");
  const CableSettings& c = s.simulation.plant().cables;
  EXPECT_EQ(c.model, CableModel::kRigid);
  EXPECT_EQ(c.restitution, 0.5);
  EXPECT_EQ(c.min_rebound_speed, 0.02);
  EXPECT_EQ(c.event_tolerance, 1e-9);
  EXPECT_EQ(parse(minimal() + "[cables]\nmodel = \"hybrid\"\n").simulation.cables.model, CableModel::kHybrid);
  // the limits themselves are admissible
  const Scenario edge = parse(minimal() + "[cables]\nrestitution = 1\nevent_tolerance = 1e-6\n");
  EXPECT_EQ(edge.simulation.cables.restitution, 1.0);
  EXPECT_EQ(edge.simulation.cables.event_tolerance, 1e-6);
  EXPECT_EQ(parse(minimal() + "[cables]\nrestitution = 0\n").simulation.cables.restitution, 0.0);
}

TEST(ParseScenarioErrors, CablesValues) {
  struct Case {
    std::string line, message;
  };
  const Case cases[] = {
      {"model = \"elastic\"", "cables.model = \"elastic\" is invalid: expected one of \"hybrid\", \"rigid\""},
      {"model = 1", "cables.model = 1 is invalid: expected one of \"hybrid\", \"rigid\""},
      {"restitution = -0.1", "cables.restitution = -0.1 is invalid: expected a number in [0, 1]"},
      {"restitution = 1.5", "cables.restitution = 1.5 is invalid: expected a number in [0, 1]"},
      {"restitution = nan", "cables.restitution = nan is invalid: expected a number in [0, 1]"},
      {"min_rebound_speed = 0", "cables.min_rebound_speed = 0 is invalid: expected a finite number > 0"},
      {"min_rebound_speed = -1e-3", "cables.min_rebound_speed = -0.001 is invalid: expected a finite number > 0"},
      {"min_rebound_speed = inf", "cables.min_rebound_speed = inf is invalid: expected a finite number > 0"},
      {"event_tolerance = 0", "cables.event_tolerance = 0 is invalid: expected a number in (0, 1e-06]"},
      {"event_tolerance = 2e-6", "cables.event_tolerance = 2e-06 is invalid: expected a number in (0, 1e-06]"},
      {"event_tolerance = -1e-13", "cables.event_tolerance = -1e-13 is invalid: expected a number in (0, 1e-06]"},
      {"restitutoin = 0.5", "unknown key cables.restitutoin in [cables]; did you mean 'restitution'?"},
  };
  for (const Case& c : cases) {
    const std::string text = minimal() + "[cables]\n" + c.line + "\n";
    EXPECT_THAT(error_of(text), HasSubstr(at(text, c.line) + c.message)) << c.line;
  }
  const std::string text = minimal() + "cables = 1\n";  // still inside [control]
  EXPECT_THAT(error_of(text), HasSubstr("unknown key control.cables in [control]"));
  const std::string not_a_table = "cables = \"rigid\"\n" + minimal();
  EXPECT_THAT(error_of(not_a_table),
              HasSubstr("test.toml:1: cables = \"rigid\" is invalid: expected a table [cables]"));
}

// ---------------------------------------------------------------- [initial] cable_extent

TEST(ParseScenario, CableExtentBelowOneIsASlackStart) {
  const Scenario s = parse(minimal() + "[initial]\ncable_extent = [0.5, 1]\n");
  EXPECT_EQ(s.initial.cable_extent, (std::array<double, kVehicles>{0.5, 1.0}));
  EXPECT_EQ(initial_state(s).taut, (std::array<bool, kVehicles>{false, true}));
  const Scenario both = parse(minimal() + "[initial]\ncable_extent = [0.25, 0.999]\n");
  EXPECT_EQ(initial_state(both).taut, (std::array<bool, kVehicles>{false, false}));
  const Scenario rigid = parse(minimal() + "[cables]\nmodel = \"rigid\"\n\n[initial]\ncable_extent = [1.0, 1.0]\n");
  EXPECT_EQ(initial_state(rigid).taut, (std::array<bool, kVehicles>{true, true})) << "taut cables are rigid's";
}

TEST(ParseScenarioErrors, CableExtentValues) {
  const std::string expected = "is invalid: expected an array of 2 numbers, each a number in (0, 1]";
  for (const char* value : {"[0, 1]", "[1, 1.5]", "[-0.5, 1]", "[1]", "[1, 1, 1]", "0.5", "[\"half\", 1]"}) {
    const std::string text = minimal() + "[initial]\ncable_extent = " + value + "\n";
    EXPECT_THAT(error_of(text), HasSubstr(at(text, "cable_extent") + "initial.cable_extent = ")) << value;
    EXPECT_THAT(error_of(text), HasSubstr(expected)) << value;
  }
}

TEST(ParseScenarioErrors, ARigidCableCannotStartSlack) {
  const std::string text = minimal() + "[cables]\nmodel = \"rigid\"\n\n[initial]\ncable_extent = [1.0, 0.5]\n";
  EXPECT_THAT(error_of(text),
              HasSubstr(at(text, "cable_extent") +
                        "initial.cable_extent = [1.0, 0.5] is invalid: expected 1 for each cable with cables.model = "
                        "\"rigid\" (line " +
                        std::to_string(line_of(text, "model = \"rigid\"")) +
                        "): a rigid cable cannot start slack; give cables.model = \"hybrid\" for a cable slack at "
                        "the start"));
}

// ---------------------------------------------------------------- initial_state() with a slack start

TEST(InitialState, ASlackStartPlacesTheVehicleAtItsExtentAlongItsCable) {
  const Scenario s = parse(minimal() +
                           "[initial]\nbar_position = [0.3, -0.2, 0.9]\nbar_yaw_deg = 35\nbar_pitch_deg = -12\n"
                           "cable_extent = [0.5, 1.0]\n\n"
                           "[[initial.vehicle]]\nid = 1\ncable_direction = [0.2, -0.1, 1.0]\n\n"
                           "[[initial.vehicle]]\nid = 2\ncable_direction = [-0.3, 0.25, 0.9]\n");
  const InitialState x0 = initial_state(s);
  const Model& m = s.model;
  EXPECT_EQ(x0.taut, (std::array<bool, kVehicles>{false, true}));
  expect_near(x0.x.p(), Vector3(0.3, -0.2, 0.9), 1e-12);
  expect_near(x0.x.n(), bar_direction(35.0 * kDeg, -12.0 * kDeg), 1e-12);
  const Vector3 directions[] = {Vector3(0.2, -0.1, 1.0).normalized(), Vector3(-0.3, 0.25, 0.9).normalized()};
  const double extent[] = {0.5, 1.0};
  for (int i = 0; i < kVehicles; ++i) {
    // p_i = p + d_i n + extent_i l_i n_i: vehicle 1 at half its cable's length, inside its sphere
    const Vector3 e_i = x0.x.p_vehicle(i) - (x0.x.p() + m.d(i) * x0.x.n());
    EXPECT_NEAR(e_i.norm(), extent[i] * m.l(i), 1e-12) << "vehicle " << i + 1;
    expect_near(e_i.normalized(), directions[i], 1e-12);
    expect_near(x0.x.v_vehicle(i), Vector3::Zero(), 1e-12);
  }
}

// ---------------------------------------------------------------- digest

/// scenarios/experiment.toml's digest before [cables] existed: a file
/// without the table keeps its identity.
constexpr std::string_view kExperimentDigest = "3ebe2c0034151cc1";

std::string experiment_text() {
  std::ifstream file(scenarios_dir() / "experiment.toml");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(ScenarioDigest, AFileWithoutCablesKeepsItsDigest) {
  EXPECT_EQ(load_scenario(scenarios_dir() / "experiment.toml").digest, kExperimentDigest);
  EXPECT_EQ(read_scenario_text(experiment_text(), "experiment.toml").digest, kExperimentDigest);
}

TEST(ScenarioDigest, CablesValuesChangeIt) {
  const std::string text = experiment_text();
  const std::string hybrid = read_scenario_text(text + "\n[cables]\nmodel = \"hybrid\"\n", "e.toml").digest;
  const std::string rigid = read_scenario_text(text + "\n[cables]\nmodel = \"rigid\"\n", "e.toml").digest;
  const std::string elastic = read_scenario_text(text + "\n[cables]\nrestitution = 0.5\n", "e.toml").digest;
  const std::string extent =
      read_scenario_text(replace(text, "[initial]\n", "[initial]\ncable_extent = [0.5, 1]\n"), "e.toml").digest;
  const std::set<std::string> digests{std::string(kExperimentDigest), hybrid, rigid, elastic, extent};
  EXPECT_EQ(digests.size(), 5u) << "a value given, even the default, is part of the file's identity";
  EXPECT_EQ(read_scenario_text(text + "\n[cables]\nrestitution = 0.50\n", "e.toml").digest, elastic)
      << "the value, not how it is written";
}

}  // namespace
}  // namespace barsim
