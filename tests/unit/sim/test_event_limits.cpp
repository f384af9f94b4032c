// The one set of limits on a run's events: what the parser refuses with a
// key, the agents and the plant refuse on the wire with the same words.
#include "core/sim/event_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace barsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SetpointEvent setpoint(Vector3 p, double pitch_deg = 0.0, double time = 1.0) {
  SetpointEvent e;
  e.sequence = 2;
  e.time = time;
  e.setpoint.p_W = p;
  e.setpoint.pitch = pitch_deg * std::numbers::pi / 180.0;
  return e;
}

DisturbanceEvent pulse(Vector3 force, double duration = 0.2, double time = 1.0) {
  return DisturbanceEvent{1, time, duration, DisturbanceTarget::kBar, force, 0.0, "pulse"};
}

TEST(EventLimits, SetpointsWithinTheLimitsPass) {
  EXPECT_FALSE(setpoint_problem(setpoint(Vector3(999.9, 0, 0), 84.9), 10.0));
  EXPECT_FALSE(setpoint_problem(setpoint(Vector3(0, 0, 1), -85.0, 10.0), 10.0)) << "at the run's end";
}

TEST(EventLimits, SetpointsBeyondThemNameTheKeyAndTheLimit) {
  const auto far = setpoint_problem(setpoint(Vector3(1500, 0, 0.4)), 10.0);
  ASSERT_TRUE(far);
  EXPECT_EQ(far->key, "position");
  EXPECT_EQ(far->message(), "position 1500 m from the origin (expected within 1000 m)");
  const auto huge = setpoint_problem(setpoint(Vector3(1e308, 1e308, 0)), 10.0);
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->what, "position 1.414e+308 m from the origin") << "no overflow to inf";
  const auto steep = setpoint_problem(setpoint(Vector3(0, 0, 1), 89.99999), 10.0);
  ASSERT_TRUE(steep);
  EXPECT_EQ(steep->key, "pitch_deg");
  EXPECT_EQ(steep->message(), "pitch 1.571 rad (expected |pitch| <= 1.484 rad, 85 deg)");
  EXPECT_EQ(setpoint_problem(setpoint(Vector3(kNaN, 0, 0)), 10.0)->what, "non-finite values");
  const auto late = setpoint_problem(setpoint(Vector3(0, 0, 1), 0.0, 10.5), 10.0);
  ASSERT_TRUE(late);
  EXPECT_EQ(late->key, "time");
  EXPECT_EQ(late->message(), "time 10.5 s (expected a time within the run, 0 to 10 s)");
  EXPECT_EQ(setpoint_problem(setpoint(Vector3(0, 0, 1), 0.0, 1e308), 10.0)->key, "time");
}

TEST(EventLimits, DisturbancesBeyondThemNameTheKeyAndTheLimit) {
  EXPECT_FALSE(disturbance_problem(pulse(Vector3(1e5, 0, 0)), 10.0));
  EXPECT_EQ(disturbance_problem(pulse(Vector3(1e308, 0, 0)), 10.0)->message(),
            "|force| 1e+308 N (expected at most 1e+05 N)");
  EXPECT_EQ(disturbance_problem(pulse(Vector3(1, 0, 0), 0.0), 10.0)->key, "duration");
  EXPECT_EQ(disturbance_problem(pulse(Vector3(kNaN, 0, 0)), 10.0)->what, "non-finite values");
  EXPECT_EQ(disturbance_problem(pulse(Vector3(1, 0, 0), 0.2, 11.0), 10.0)->key, "time");
  DisturbanceEvent off = pulse(Vector3(1, 0, 0));
  off.bar_offset = 2000.0;
  EXPECT_EQ(disturbance_problem(off, 10.0)->key, "bar_offset");
}

TEST(EventLimits, DifferencesFromTheScenarioNameTheField) {
  const SetpointEvent a = setpoint(Vector3(0.3, 0, 0.6));
  SetpointEvent b = a;
  EXPECT_FALSE(difference(a, b));
  b.setpoint.p_W(0) = 0.4;
  EXPECT_EQ(difference(b, a).value_or(""), "position (0.4, 0, 0.6) instead of (0.3, 0, 0.6)");
  b = a;
  b.time = 2.0;
  EXPECT_EQ(difference(b, a).value_or(""), "time 2 s instead of 1 s");
  const DisturbanceEvent p = pulse(Vector3(5, 0, 0));
  DisturbanceEvent q = p;
  EXPECT_FALSE(difference(p, q));
  q.force(0) = 6.0;
  EXPECT_EQ(difference(q, p).value_or(""), "force (6, 0, 0) instead of (5, 0, 0)");
  q = p;
  q.target = DisturbanceTarget::kVehicle1;
  EXPECT_TRUE(difference(q, p));
}

}  // namespace
}  // namespace barsim
