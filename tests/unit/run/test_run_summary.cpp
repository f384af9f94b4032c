#include "core/run/run_summary.hpp"

#include <gtest/gtest.h>
#include <numbers>

#include "core/control/integral_equilibrium.hpp"
#include "core/run/closed_loop.hpp"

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
duration = 10.0
[[timeline.setpoint]]
time = 0.0
position = [0.0, 0.0, 1.0]
label = "hover"
[[timeline.setpoint]]
time = 2.0
position = [1.0, 0.0, 1.0]
yaw_deg = 30.0
label = "move"
[[timeline.disturbance]]
time = 6.0
duration = 0.2
target = "vehicle1"
force = [0.0, 5.0, 0.0]
label = "kick"
)";

/// A synthetic trajectory: the bar's position and yaw as functions of time.
template <typename Position, typename Yaw>
RunSummary synthetic(const Scenario& s, Position position, Yaw yaw_deg) {
  RunSummaryBuilder b(s);
  for (std::int64_t k = 0; k <= s.simulation.steps(); ++k) {
    StepRecord r;
    r.step = k;
    r.t = static_cast<double>(k) * 0.01;
    r.x.p() = position(r.t);
    const double yaw = yaw_deg(r.t) * std::numbers::pi / 180.0;
    r.x.n() = Vector3(std::cos(yaw), std::sin(yaw), 0.0);
    r.tension = {10.0 - r.t, 9.0};
    r.command[0].u = Vector3(0, 0, 20.0 + r.t);
    r.command[1].saturated = r.t >= 3.0 && r.t < 3.5 ? 1u : 0u;
    b.add(r);
  }
  return b.finish();
}

TEST(RunSummary, AnglesOfABarDirection) {
  const double yaw = 2.5, pitch = -0.3;
  const Vector3 n(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  EXPECT_NEAR(yaw_of(n), yaw, 1e-15);
  EXPECT_NEAR(pitch_of(n), pitch, 1e-15);
  EXPECT_NEAR(angle_difference(3.1, -3.1), 6.2 - 2 * std::numbers::pi, 1e-15);
}

TEST(RunSummary, PhasesAreCutAtEveryEvent) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  const RunSummary sum = synthetic(
      s, [](double t) { return Vector3(t < 2.0 ? 0.0 : 1.0, 0.0, 1.0); },
      [](double t) { return t < 2.0 ? 0.0 : 30.0; });
  ASSERT_EQ(sum.phases.size(), 3u);
  EXPECT_EQ(sum.phases[0].kind, "start");
  EXPECT_EQ(sum.phases[0].label, "hover");
  EXPECT_EQ(sum.phases[1].kind, "setpoint");
  EXPECT_EQ(sum.phases[1].label, "move");
  EXPECT_EQ(sum.phases[1].start, 2.0);
  EXPECT_EQ(sum.phases[1].end, 6.0);
  EXPECT_EQ(sum.phases[2].kind, "disturbance");
  EXPECT_EQ(sum.phases[2].label, "kick");
  EXPECT_NEAR(sum.phases[2].end, 10.01, 1e-12);
  EXPECT_TRUE(sum.all_phases_settled);
  EXPECT_TRUE(sum.converged);
  EXPECT_EQ(*sum.phases[1].settling_time, 0.0);  // on target from the first step of the phase
}

TEST(RunSummary, SettlingOvershootAndSteadyStateOfAStep) {
  // x(t) = 1 - exp(-(t-2)) cos(3 (t-2)) after the move at t = 2: an overshoot
  // of about 0.35 m; yaw jumps to 33 deg, then 30.5 deg after t = 4.
  const Scenario s = parse_scenario(kScenario, "s.toml");
  const auto x = [](double t) { return t < 2.0 ? 0.0 : 1.0 - std::exp(-(t - 2.0)) * std::cos(3.0 * (t - 2.0)); };
  const RunSummary sum = synthetic(
      s, [&](double t) { return Vector3(x(t), 0.0, 1.0); },
      [](double t) { return t < 2.0   ? 0.0
                            : t < 4.0 ? 33.0
                                      : 30.5; });
  const PhaseSummary& move = sum.phases[1];
  double peak = 0.0;
  for (double t = 2.0; t < 6.0; t += 0.01) peak = std::max(peak, x(t) - 1.0);
  EXPECT_NEAR(*move.overshoot, peak, 1e-12);
  EXPECT_NEAR(*move.overshoot_percent, 100.0 * peak, 1e-9);
  EXPECT_NEAR(*move.overshoot_deg, 3.0, 1e-9);
  ASSERT_TRUE(move.settled);
  // Within 2 cm for good once exp(-(t-2)) |cos| < 0.02, and the yaw within 2 deg after t = 4.
  double last_out = 2.0;
  for (double t = 2.0; t < 6.0; t += 0.01) {
    if (std::abs(x(t) - 1.0) >= kPositionTolerance || t < 4.0) last_out = t;
  }
  EXPECT_NEAR(*move.settling_time, last_out + 0.01 - 2.0, 0.011);
  double mean = 0.0;
  int n = 0;
  for (int k = 500; k < 600; ++k, ++n) mean += std::abs(x(k * 0.01) - 1.0);  // the last second, [5, 6)
  EXPECT_NEAR(move.steady_state_position_error, mean / n, 1e-12);
  EXPECT_NEAR(move.steady_state_angle_error_deg, 0.5, 1e-9);
  EXPECT_EQ(move.min_tension[0], 10.0 - 5.99);
  EXPECT_NEAR(move.peak_input[0], 25.99, 1e-12);
  EXPECT_NEAR(move.saturation_time[1], 0.5, 1e-9);
}

TEST(RunSummary, RecoveryTimeAfterAPulseAndAnUnsettledPhase) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  // After the kick at t = 6 the bar leaves by 10 cm and is back at t = 7.5.
  const RunSummary sum = synthetic(
      s,
      [](double t) {
        const double dy = t >= 6.0 && t < 7.5 ? 0.1 : 0.0;
        return Vector3(t < 2.0 ? 0.0 : 1.0, dy, 1.0);
      },
      [](double t) { return t < 2.0 ? 0.0 : 30.0; });
  const PhaseSummary& kick = sum.phases[2];
  EXPECT_NEAR(*kick.settling_time, 1.5, 1e-9);
  EXPECT_NEAR(kick.max_position_error, 0.1, 1e-12);
  EXPECT_FALSE(kick.overshoot.has_value());

  const RunSummary drift = synthetic(
      s, [](double t) { return Vector3(t < 2.0 ? 0.0 : 0.5, 0.0, 1.0); },
      [](double t) { return t < 2.0 ? 0.0 : 30.0; });
  EXPECT_FALSE(drift.phases[1].settled);
  EXPECT_FALSE(drift.phases[1].settling_time.has_value());
  EXPECT_FALSE(drift.all_phases_settled);
  EXPECT_FALSE(drift.converged);
}

TEST(RunSummary, VehiclesIntegratorsAndJson) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  RunSummaryBuilder b(s);
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { b.add(r); });
  const RunSummary sum = b.finish();
  EXPECT_EQ(sum.steps, 1000);
  EXPECT_EQ(sum.vehicle[0].xi_equilibrium, equilibrium_integrators(s.model, s.control.vehicles)[0]);
  EXPECT_GT(sum.vehicle[1].min_tension, 0.0);
  const nlohmann::json j = to_json(sum);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["phases"].size(), 3u);
  EXPECT_EQ(j["phases"][1]["label"], "move");
  EXPECT_TRUE(j["phases"][0].contains("settling_time_s"));
  EXPECT_EQ(j["phases"][2]["overshoot_m"], nullptr);
  EXPECT_NE(phases_table(j).find("kick"), std::string::npos);
  EXPECT_EQ(j["vehicles"]["1"]["law"], "barsim");
  EXPECT_EQ(j["vehicles"]["1"]["xi_error"], sum.vehicle[0].xi_final - *sum.vehicle[0].xi_equilibrium);
}

TEST(RunSummary, AVehicleOnItsOwnLawHasNoIntegratorToJudgeAndTheBarDecides) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  RunSummaryBuilder barsim(s), bridged(s);
  bridged.set_law(1, VehicleLaw::kOwn);
  bridged.set_law(0, VehicleLaw::kUnknown);
  ClosedLoopSimulation(s).run([&](const StepRecord& r) {
    barsim.add(r);
    bridged.add(r);
  });
  const nlohmann::json ours = to_json(barsim.finish()), theirs = to_json(bridged.finish());
  for (const char* vehicle : {"1", "2"}) {
    EXPECT_EQ(theirs["vehicles"][vehicle]["xi_equilibrium"], nullptr) << vehicle;
    EXPECT_EQ(theirs["vehicles"][vehicle]["xi_error"], nullptr) << vehicle;
    EXPECT_EQ(theirs["vehicles"][vehicle]["xi_final"], ours["vehicles"][vehicle]["xi_final"]) << vehicle;
  }
  EXPECT_EQ(theirs["vehicles"]["1"]["law"], "unknown");
  EXPECT_EQ(theirs["vehicles"]["2"]["law"], "own");
  EXPECT_EQ(theirs["converged"], ours["converged"]);  // the same bar, the same verdict
  EXPECT_EQ(theirs["final"], ours["final"]);
}

}  // namespace
}  // namespace barsim
