// core/sim/physics_check: when the run must stop because the model no longer
// describes the world.
#include "core/sim/physics_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace barsim {
namespace {

using ::testing::HasSubstr;

MechanicalState hovering() {
  MechanicalState x;
  x.p() = Vector3(0.0, 0.0, 0.5);
  x.n() = Vector3(1.0, 0.0, 0.0);
  x.p_vehicle(0) = Vector3(1.0, 0.0, 1.95);
  x.p_vehicle(1) = Vector3(-1.0, 0.0, 1.7);
  return x;
}

/// A step of a plant with rigid cables, with these smallest tensions.
StepDiagnostics taut(double t1 = 20.0, double t2 = 25.0) {
  StepDiagnostics d;
  d.min_tension = {t1, t2};
  d.slack_is_fault = true;
  return d;
}

TEST(PhysicsCheck, AHoveringStateWithTautCablesIsFine) {
  EXPECT_FALSE(check_physics(hovering(), taut(), 1.0));
  MechanicalState fast = hovering();
  fast.v() = Vector3(99.0, 0.0, 0.0);  // below the bound
  EXPECT_FALSE(check_physics(fast, taut(), 1.0));
}

TEST(PhysicsCheck, ASlackCableNamesTheCableTheTimeAndTheTension) {
  for (const double tension : {0.0, -3.5}) {
    const auto fault = check_physics(hovering(), taut(20.0, tension), 2.5);
    ASSERT_TRUE(fault);
    EXPECT_EQ(fault->quantity, "T2");
    EXPECT_EQ(fault->value, tension);
    EXPECT_EQ(fault->t, 2.5);
    EXPECT_THAT(fault->message, HasSubstr("cable 2 went slack in the step to t = 2.500 s"));
    EXPECT_THAT(fault->message, HasSubstr("rigid-cable model no longer holds"));
  }
  EXPECT_EQ(check_physics(hovering(), taut(-1.0, 5.0), 1.0)->quantity, "T1");
}

TEST(PhysicsCheck, HybridCablesMayGoSlackButNotChatter) {
  StepDiagnostics hybrid = taut(0.0, 12.0);
  hybrid.slack_is_fault = false;
  EXPECT_FALSE(check_physics(hovering(), hybrid, 1.0));
  hybrid.cables_chatter = true;
  hybrid.cables.event_count = kMaxCableEvents;
  const auto fault = check_physics(hovering(), hybrid, 1.25);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->quantity, "cable events");
  EXPECT_THAT(fault->message, HasSubstr("the cables chatter: more than 8 slack and snap events in the step to t = "
                                        "1.250 s"));
}

TEST(PhysicsCheck, ANonFiniteTensionOrStateStops) {
  const auto tension = check_physics(hovering(), taut(std::nan(""), 5.0), 1.0);
  ASSERT_TRUE(tension);
  EXPECT_EQ(tension->quantity, "T1");
  EXPECT_THAT(tension->message, HasSubstr("cable 1's tension became non-finite in the step to t = 1.000 s"));
  MechanicalState x = hovering();
  x.w()(2) = std::numeric_limits<double>::infinity();
  const auto fault = check_physics(x, taut(), 3.0);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->quantity, "state");
  EXPECT_THAT(fault->message, HasSubstr("the state became non-finite at t = 3.000 s"));
}

TEST(PhysicsCheck, ADivergingStateNamesTheQuantityAndItsValue) {
  MechanicalState x = hovering();
  x.v_vehicle(1) = Vector3(0.0, 150.0, 0.0);
  auto fault = check_physics(x, taut(), 4.0);
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->quantity, "|v2|");
  EXPECT_DOUBLE_EQ(fault->value, 150.0);
  EXPECT_THAT(fault->message, HasSubstr("the state diverged at t = 4.000 s: |v2| = 150 m/s (bound 100 m/s)"));

  x = hovering();
  x.p() = Vector3(0.0, 2000.0, 0.0);
  EXPECT_EQ(check_physics(x, taut(), 4.0)->quantity, "|p|");
  x = hovering();
  x.w() = Vector3(0.0, 0.0, 101.0);
  EXPECT_EQ(check_physics(x, taut(), 4.0)->quantity, "|w|");
  // The bounds are parameters.
  EXPECT_FALSE(check_physics(x, taut(), 4.0, DivergenceLimits{1000.0, 100.0, 200.0}));
}

}  // namespace
}  // namespace barsim
