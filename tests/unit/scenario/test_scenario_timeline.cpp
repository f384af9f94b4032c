// Unit tests for the [timeline] table of a scenario file: setpoints
// (absolute, relative, normal forces) and disturbances.
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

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

}  // namespace
}  // namespace barsim
