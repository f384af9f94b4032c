// Unit tests for the [initial] table of a scenario file and initial_state().
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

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

}  // namespace
}  // namespace barsim
