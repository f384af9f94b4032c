#include "core/sim/timeline.hpp"

#include <gtest/gtest.h>

namespace barsim {
namespace {

TEST(Timeline, EventsMapToTheFirstStepAtOrAfterThem) {
  EXPECT_EQ(first_step_at(0.0, 0.01), 0);
  EXPECT_EQ(first_step_at(0.55, 0.01), 55);  // 0.55 / 0.01 = 55.000000000000007
  EXPECT_EQ(first_step_at(0.555, 0.01), 56);
  EXPECT_EQ(first_step_at(55.0, 0.01), 5500);
  EXPECT_EQ(first_step_at(1.0 / 3.0, 0.1), 4);
}

TEST(Timeline, SetpointsAreHandedOutOnceAtTheirStep) {
  SetpointSchedule s;
  s.add(SetpointEvent{2, 0.5, PoseSetpoint{Vector3(1, 0, 0), 0.0, 0.0}, ""});
  s.add(SetpointEvent{1, 0.0, PoseSetpoint{}, ""});
  s.add(SetpointEvent{3, 0.5, PoseSetpoint{Vector3(2, 0, 0), 0.0, 0.0}, ""});  // same time: the later sequence wins
  ASSERT_TRUE(s.due(0, 0.1).has_value());
  EXPECT_FALSE(s.due(0, 0.1).has_value());
  EXPECT_FALSE(s.due(4, 0.1).has_value());
  const auto at5 = s.due(5, 0.1);
  ASSERT_TRUE(at5.has_value());
  EXPECT_EQ(at5->sequence, 3u);
  EXPECT_EQ(at5->setpoint.p_W(0), 2.0);
  EXPECT_TRUE(s.empty());
}

TEST(Timeline, DisturbanceImpulseIsExactForAnyStep) {
  DisturbanceSchedule d;
  d.add(DisturbanceEvent{1, 0.123, 0.2, DisturbanceTarget::kVehicle2, Vector3(0, 15.0, 0), 0.0, ""});
  for (double h : {0.01, 0.007, 0.05, 0.3}) {
    Vector3 impulse = Vector3::Zero();
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(1.0 / h) + 2; ++k) {
      const Loads l = d.over_step(k, h, Vector3::UnitX());
      impulse += l.vehicle_force[1] * h;
      EXPECT_EQ(l.vehicle_force[0], Vector3::Zero());
      EXPECT_EQ(l.bar_force, Vector3::Zero());
    }
    EXPECT_NEAR(impulse(1), 15.0 * 0.2, 1e-12) << "h = " << h;
  }
}

TEST(Timeline, BarPulseOffTheCentreAddsATorque) {
  DisturbanceSchedule d;
  d.add(DisturbanceEvent{1, 0.0, 1.0, DisturbanceTarget::kBar, Vector3(0, 2.0, 0), 0.8, "pulse"});
  const Loads l = d.over_step(0, 0.1, Vector3::UnitX());
  EXPECT_EQ(l.bar_force, Vector3(0, 2.0, 0));
  EXPECT_LT((l.bar_torque - Vector3(0, 0, 1.6)).norm(), 1e-15);  // 0.8 e1 x 2 e2
}

TEST(Timeline, APulseStartsInTheFirstStepItActsInOnce) {
  DisturbanceSchedule d;
  const double h = 0.125;  // exact in binary: step 3 starts at exactly 0.375
  d.add(DisturbanceEvent{1, 0.3, 0.2, DisturbanceTarget::kBar, Vector3(1, 0, 0), 0.0, "mid-step"});
  d.add(DisturbanceEvent{2, 0.375, 0.2, DisturbanceTarget::kVehicle1, Vector3(1, 0, 0), 0.0, "on a step"});
  std::vector<std::vector<std::uint32_t>> started;
  for (std::int64_t k = 0; k < 6; ++k) started.push_back(d.starting(k, h));
  // Pulse 1 acts from inside step 2; pulse 2 from the start of step 3; both
  // act in step 3 too, but each starts once, where over_step() first applies it.
  EXPECT_EQ(started, (std::vector<std::vector<std::uint32_t>>{{}, {}, {1}, {2}, {}, {}}));
  EXPECT_GT(d.over_step(2, h, Vector3::UnitX()).bar_force.norm(), 0.0);
  EXPECT_EQ(d.over_step(1, h, Vector3::UnitX()).bar_force.norm(), 0.0);
}

TEST(Timeline, ThrustIsAddedToTheDisturbance) {
  Loads disturbance;
  disturbance.vehicle_force[0] = Vector3(1, 0, 0);
  const Loads l = with_thrust(disturbance, {Vector3(0, 0, 20), Vector3(0, 0, 30)});
  EXPECT_EQ(l.vehicle_force[0], Vector3(1, 0, 20));
  EXPECT_EQ(l.vehicle_force[1], Vector3(0, 0, 30));
}

}  // namespace
}  // namespace barsim
