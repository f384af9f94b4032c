// Unit tests for what the scenario reader refuses and how it says so: TOML
// syntax, missing tables and keys, types, ranges, the bar's shape and
// unknown keys.
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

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
  EXPECT_THAT(error_of(text),
              HasSubstr("test.toml:1: unknown key title in [top level]; valid keys here: analysis, "
                        "cables, control, initial, scenario, sensing, simulation, timeline, verdict, wind, world"));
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

}  // namespace
}  // namespace barsim
