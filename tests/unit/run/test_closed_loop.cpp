#include "core/run/closed_loop.hpp"

#include <gtest/gtest.h>

#include "core/control/integral_equilibrium.hpp"
#include "core/run/run_summary.hpp"

namespace barsim {
namespace {

constexpr const char* kExperimentWorld = R"(
[world]
g = 9.81
[world.bar]
mass = 1.48
inertia = 1.2933333333333334
[[world.vehicle]]
id = 1
mass = 2.22
cable_length = 1.45
attachment = 1.0
[[world.vehicle]]
id = 2
mass = 3.53
cable_length = 1.2
attachment = -1.0
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = 4.0
bar_mass_estimate = 0.0
)";

Scenario scenario(const std::string& extra) { return parse_scenario(std::string(kExperimentWorld) + extra, "t.toml"); }

std::vector<StepRecord> run(const Scenario& s) {
  std::vector<StepRecord> records;
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { records.push_back(r); });
  return records;
}

TEST(ClosedLoop, ConvergesFromAPerturbedStartWithTheIntegratorsAtXiStar) {
  const Scenario s = scenario(R"(
[simulation]
duration = 150.0
[initial]
bar_position = [0.2, -0.1, 0.1]
bar_yaw_deg = 20.0
bar_velocity = [0.1, 0.0, 0.0]
[[initial.vehicle]]
id = 2
cable_direction = [0.2, 0.1, 1.0]
[[timeline.setpoint]]
time = 0.0
position = [0.0, 0.0, 0.5]
yaw_deg = 0.0
)");
  const std::vector<StepRecord> records = run(s);
  ASSERT_EQ(records.size(), 15001u);
  const StepRecord& last = records.back();
  EXPECT_LT((last.x.p() - Vector3(0, 0, 0.5)).norm(), 1e-3);
  EXPECT_LT(std::abs(yaw_of(last.x.n())), 1e-3);
  EXPECT_LT(last.x.v().norm(), 1e-3);
  // m_hat = 0: the integrators converge to xi* of errata E4.
  const auto xi_star = equilibrium_integrators(s.model, s.control.vehicles);
  for (int j = 0; j < kVehicles; ++j) {
    EXPECT_NEAR(last.command[j].xi, xi_star[j], 1e-3 * std::abs(xi_star[j])) << "vehicle " << j + 1;
  }
  double min_tension = 1e9, max_residual = 0.0;
  for (const StepRecord& r : records) {
    min_tension = std::min({min_tension, r.tension[0], r.tension[1]});
    max_residual = std::max(max_residual, r.residual);
  }
  EXPECT_GT(min_tension, 0.0);
  EXPECT_LT(max_residual, 1e-12);
}

TEST(ClosedLoop, IsDeterministic) {
  const Scenario s = scenario("[simulation]\nduration = 5.0\n[initial]\nbar_yaw_deg = 10.0\n");
  const auto a = run(s), b = run(s);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].x.x, b[k].x.x);
    ASSERT_EQ(a[k].command[1].thrust, b[k].command[1].thrust);
  }
}

TEST(ClosedLoop, SetpointTakesEffectAtItsStep) {
  const std::string base =
      "[simulation]\nduration = 2.0\n[[timeline.setpoint]]\ntime = 0.0\nposition = [0.0, 0.0, 0.0]\n";
  const auto still = run(scenario(base));
  const auto moved = run(scenario(base + "[[timeline.setpoint]]\ntime = 1.0\nposition = [0.5, 0.0, 0.0]\n"));
  for (size_t k = 0; k < 100; ++k) ASSERT_EQ(still[k].command[0].u, moved[k].command[0].u) << "step " << k;
  EXPECT_NE(still[100].command[0].u, moved[100].command[0].u);
  EXPECT_EQ(still[100].x.x, moved[100].x.x);  // the plant sees it one step later
  EXPECT_NE(still[101].x.x, moved[101].x.x);
}

TEST(ClosedLoop, DisturbanceImpulseChangesTheMomentumExactly) {
  const std::string base = "[simulation]\nduration = 2.0\n";
  const Scenario s = scenario(base + R"(
[[timeline.disturbance]]
time = 0.5
duration = 0.2
target = "vehicle2"
force = [0.0, 10.0, 0.0]
)");
  const auto calm = run(scenario(base));
  const auto kicked = run(s);
  for (size_t k = 0; k <= 50; ++k) ASSERT_EQ(calm[k].x.x, kicked[k].x.x) << "step " << k;
  EXPECT_GT(kicked[51].x.v_vehicle(1)(1), calm[51].x.v_vehicle(1)(1));
  // Loads are held over each step, so RK4 and the mass-weighted projection
  // change the total momentum by exactly h * (sum of external forces):
  // here the 2 N s impulse plus the vehicles' lateral thrust.
  const Model& m = s.model;
  const auto P_y = [&](const StepRecord& r) {
    return m.m() * r.x.v()(1) + m.m_vehicle(0) * r.x.v_vehicle(0)(1) + m.m_vehicle(1) * r.x.v_vehicle(1)(1);
  };
  double thrust_impulse = 0.0;
  for (size_t k = 50; k < 70; ++k) {
    thrust_impulse += 0.01 * (kicked[k].command[0].thrust(1) + kicked[k].command[1].thrust(1));
  }
  EXPECT_NEAR(P_y(kicked[70]) - P_y(kicked[50]), 10.0 * 0.2 + thrust_impulse, 1e-11);
}

}  // namespace
}  // namespace barsim
