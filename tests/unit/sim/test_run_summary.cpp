#include "core/sim/run_summary.hpp"

#include <gtest/gtest.h>
#include <numbers>

#include "core/control/vehicle_controller.hpp"
#include "core/sim/closed_loop.hpp"

namespace barsim {
namespace {

constexpr const char* kScenario = R"(
[world.bar]
mass = 1.0
inertia = 0.5
[[world.vehicle]]
id = 1
mass = 2.0
cable_length = 1.0
attachment = 0.8
[[world.vehicle]]
id = 2
mass = 2.0
cable_length = 1.0
attachment = -0.8
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = 4.0
[simulation]
duration = 1.0
[[timeline.setpoint]]
time = 0.0
position = [0.0, 0.0, 1.0]
[[timeline.setpoint]]
time = 0.5
position = [1.0, 0.0, 1.0]
yaw_deg = 30.0
)";

TEST(RunSummary, AnglesOfABarDirection) {
  const double yaw = 2.5, pitch = -0.3;
  const Vector3 n(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  EXPECT_NEAR(yaw_of(n), yaw, 1e-15);
  EXPECT_NEAR(pitch_of(n), pitch, 1e-15);
  EXPECT_NEAR(angle_difference(3.1, -3.1), 6.2 - 2 * std::numbers::pi, 1e-15);
}

TEST(RunSummary, ComparesTheLastStateWithTheSetpointThenInForce) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  RunSummaryBuilder b(s);
  StepRecord r;
  r.step = 100;
  r.t = 1.0;
  r.x.p() = Vector3(1.005, 0.0, 1.0);
  r.x.n() = Vector3(std::cos(0.5), std::sin(0.5), 0.0);  // 28.6 deg
  r.tension = {9.0, 8.5};
  r.command[0].u = Vector3(0, 3, 4);
  r.command[1].saturated = 1;
  r.command[0].xi = -2.0;
  b.add(r);
  r.tension = {7.0, 8.0};
  b.add(r);
  const RunSummary sum = b.finish();
  EXPECT_NEAR(sum.final_position_error, 0.005, 1e-12);
  EXPECT_NEAR(sum.final_yaw_error_deg, 0.5 * 180 / std::numbers::pi - 30.0, 1e-9);
  EXPECT_TRUE(sum.converged);
  EXPECT_EQ(sum.vehicle[0].min_tension, 7.0);
  EXPECT_EQ(sum.vehicle[0].peak_input, 5.0);
  EXPECT_EQ(sum.vehicle[1].saturated_steps, 2);
  EXPECT_EQ(sum.vehicle[0].xi_final, -2.0);
  EXPECT_EQ(sum.vehicle[0].xi_equilibrium, equilibrium_integrators(s.model, s.control.vehicles)[0]);
  const nlohmann::json j = to_json(sum);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["vehicles"]["1"]["min_tension_N"], 7.0);
  EXPECT_TRUE(j["converged"].get<bool>());
}

TEST(RunSummary, AFarStateIsNotConverged) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  RunSummaryBuilder b(s);
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { b.add(r); });
  const RunSummary sum = b.finish();
  EXPECT_EQ(sum.steps, 100);
  EXPECT_FALSE(sum.converged);  // the 1 m move started 0.5 s ago
  EXPECT_GT(sum.final_position_error, 0.5);
}

}  // namespace
}  // namespace barsim
