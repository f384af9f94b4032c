#include "core/run/run_summary.hpp"

#include <fmt/format.h>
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

/// A synthetic trajectory: the bar's state (`state(t, x)` fills it in) as a function of time.
template <typename State>
RunSummary synthetic_states(const Scenario& s, State state) {
  RunSummaryBuilder b(s);
  for (std::int64_t k = 0; k <= s.simulation.steps(); ++k) {
    StepRecord r;
    r.step = k;
    r.t = static_cast<double>(k) * 0.01;
    r.x.n() = kE1;
    state(r.t, r.x);
    r.tension = {10.0 - r.t, 9.0};
    r.command[0].u = Vector3(0, 0, 20.0 + r.t);
    r.command[1].saturated = r.t >= 3.0 && r.t < 3.5 ? 1u : 0u;
    b.add(r);
  }
  return b.finish();
}

/// A bar at rest: its position and yaw as functions of time.
template <typename Position, typename Yaw>
RunSummary synthetic(const Scenario& s, Position position, Yaw yaw_deg) {
  return synthetic_states(s, [&](double t, MechanicalState& x) {
    x.p() = position(t);
    const double yaw = yaw_deg(t) * std::numbers::pi / 180.0;
    x.n() = Vector3(std::cos(yaw), std::sin(yaw), 0.0);
  });
}

/// kScenario with its timeline replaced by `timeline` and `verdict` added.
std::string scenario_with(const std::string& timeline, const std::string& verdict) {
  const std::string base = kScenario;
  return base.substr(0, base.find("[[timeline.setpoint]]")) + timeline + verdict;
}

/// A hover at [0, 0, 1] from t = 0 and, from t = `last`, a setpoint 1 m away labelled "end".
std::string hover_then_end(double last) {
  return fmt::format(
      "[[timeline.setpoint]]\ntime = 0.0\nposition = [0.0, 0.0, 1.0]\nlabel = \"hover\"\n"
      "[[timeline.setpoint]]\ntime = {}\nposition = [1.0, 0.0, 1.0]\nlabel = \"end\"\n",
      last);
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
  // The hover is 2 s, shorter than the default 3 s window: not judged, and left out of all_phases_settled.
  EXPECT_FALSE(sum.phases[0].judged);
  EXPECT_EQ(sum.phases[0].not_judged, "not judged: 2 s left, the window is 3 s");
  EXPECT_FALSE(sum.phases[0].settled);
  EXPECT_TRUE(sum.phases[1].judged);
  EXPECT_EQ(sum.phases_not_judged, 1);
  EXPECT_TRUE(sum.all_phases_settled);
  EXPECT_TRUE(sum.converged);
  EXPECT_EQ(sum.convergence_reason, "inside every band through the last 3 s window");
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
    if (std::abs(x(t) - 1.0) >= s.verdict.position_band || t < 4.0) last_out = t;
  }
  EXPECT_NEAR(*move.settling_time, last_out + 0.01 - 2.0, 0.011);
  double mean = 0.0;
  int n = 0;
  for (int k = 300; k < 600; ++k, ++n) mean += std::abs(x(k * 0.01) - 1.0);  // the last window, [3, 6)
  EXPECT_NEAR(*move.steady_state_position_error, mean / n, 1e-12);
  EXPECT_NEAR(*move.steady_state_angle_error_deg, (1.0 * 3.0 + 2.0 * 0.5) / 3.0, 1e-9);  // 33 deg to t = 4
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
  EXPECT_EQ(outcome_from_json(j).status, RunStatus::kCompleted);
  EXPECT_TRUE(j["failed_process"].is_null());
  EXPECT_EQ(j["phases"].size(), 3u);
  EXPECT_EQ(j["phases"][1]["label"], "move");
  EXPECT_TRUE(j["phases"][0].contains("settling_time_s"));
  EXPECT_EQ(j["phases"][2]["overshoot_m"], nullptr);
  EXPECT_NE(phases_table(j).find("kick"), std::string::npos);
  EXPECT_EQ(j["vehicles"]["1"]["law"], "barsim");
  EXPECT_EQ(j["vehicles"]["1"]["xi_error"], sum.vehicle[0].xi_final - *sum.vehicle[0].xi_equilibrium);
}

TEST(RunSummary, TheOutcomeTextNamesTheCablesOnlyWhenTheyWentSlack) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  const RunSummary taut = synthetic_states(s, [](double, MechanicalState&) {});
  EXPECT_EQ(outcome_text(to_json(taut)).find("cables:"), std::string::npos) << outcome_text(to_json(taut));
  RunSummaryBuilder b(s);
  for (std::int64_t k = 0; k <= s.simulation.steps(); ++k) {
    StepRecord r;
    r.step = k;
    r.t = static_cast<double>(k) * 0.01;
    r.x.n() = kE1;
    if (k == 101) r.cables.events[r.cables.event_count++] = {1.005, 1, CableEventKind::kSlack, 0.0, 0.0, false};
    if (k == 131) r.cables.events[r.cables.event_count++] = {1.305, 1, CableEventKind::kSnap, 0.8, 0.25, true};
    r.cables.taut[1] = k < 101 || k >= 131;
    b.add(r);
  }
  const std::string text = outcome_text(to_json(b.finish()));
  EXPECT_NE(text.find("  cables: slack 0 s (cable 1), 0.3 s (cable 2); 1 snaps, 0.25 J lost\n"), std::string::npos)
      << text;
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

TEST(RunSummary, ABarInsideThePositionBandButStillMovingHasNotConverged) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  // At rest on the final target, then from t = 9.9 sweeping through it at 0.19 m/s: at the last sample (t = 10)
  // it is on target, inside the position band all along.
  const auto moving = [](double t, MechanicalState& x) {
    x.p() = Vector3(1.0, t < 9.895 ? 0.0 : 0.19 * (t - 10.0), 1.0);
    x.n() = Vector3(std::cos(std::numbers::pi / 6.0), std::sin(std::numbers::pi / 6.0), 0.0);
    if (t >= 9.895) x.v() = Vector3(0.0, 0.19, 0.0);
  };
  const RunSummary sum = synthetic_states(s, moving);
  EXPECT_LT(sum.final_position_error, s.verdict.position_band);  // the last sample alone would say converged
  EXPECT_FALSE(sum.converged);
  EXPECT_TRUE(sum.convergence_judged);
  EXPECT_EQ(sum.convergence_reason, "the bar still moves, at up to 0.19 m/s in the last 3 s window (band 0.05 m/s)");
  ASSERT_TRUE(sum.window_worst.has_value());
  EXPECT_NEAR(sum.window_worst->speed, 0.19, 1e-15);
  EXPECT_NEAR(sum.window_start, 7.01, 1e-12);
  EXPECT_NEAR(sum.window_end, 10.01, 1e-12);
  EXPECT_FALSE(sum.phases[2].settled);  // the kick phase left the speed band at its end
  EXPECT_EQ(sum.phases[2].settling_time, std::nullopt);

  const nlohmann::json j = to_json(sum);
  EXPECT_EQ(j["converged"], false);
  EXPECT_EQ(j["convergence"]["converged"], false);
  EXPECT_EQ(j["convergence"]["judged"], true);
  EXPECT_EQ(j["convergence"]["reason"], sum.convergence_reason);
  EXPECT_EQ(j["convergence"]["outside"], nlohmann::json({"speed"}));
  EXPECT_NEAR(j["convergence"]["worst"]["speed_m_s"].get<double>(), 0.19, 1e-15);
  EXPECT_NEAR(j["convergence"]["worst"]["position_error_m"].get<double>(), 0.019, 1e-12);
  EXPECT_EQ(j["phases"][2]["verdict"], "never");
  EXPECT_NE(outcome_text(j).find("converged: no: the bar still moves, at up to 0.19 m/s in the last 3 s window"),
            std::string::npos)
      << outcome_text(j);

  // Turning at 0.2 rad/s (11.5 deg/s) through its yaw in the last 0.05 s: the angular-rate band.
  const RunSummary turning = synthetic_states(s, [](double t, MechanicalState& x) {
    const double yaw = std::numbers::pi / 6.0 + (t < 9.945 ? 0.0 : 0.2 * (t - 10.0));
    x.p() = Vector3(1.0, 0.0, 1.0);
    x.n() = Vector3(std::cos(yaw), std::sin(yaw), 0.0);
    if (t >= 9.945) x.w() = Vector3(0.0, 0.0, 0.2);
  });
  EXPECT_FALSE(turning.converged);
  EXPECT_EQ(turning.convergence_reason,
            "the bar still turns, at up to 11.5 deg/s in the last 3 s window (band 5 deg/s)");
}

TEST(RunSummary, TheSettlingTimeWaitsForPositionAngleSpeedAndAngularRate) {
  const Scenario s = parse_scenario(kScenario, "s.toml");
  // The move phase [2, 6): on target from t = 3, but still moving (0.1 m/s) until t = 4 and
  // turning (0.2 rad/s) until t = 4.5 (each change half a step before the sample it is meant for).
  const RunSummary sum = synthetic_states(s, [](double t, MechanicalState& x) {
    x.p() = Vector3(t < 1.995 ? 0.0 : t < 2.995 ? 0.5 : 1.0, 0.0, 1.0);
    x.n() = t < 1.995 ? kE1 : Vector3(std::cos(std::numbers::pi / 6.0), std::sin(std::numbers::pi / 6.0), 0.0);
    if (t >= 1.995 && t < 3.995) x.v() = Vector3(0.1, 0.0, 0.0);
    if (t >= 1.995 && t < 4.495) x.w() = Vector3(0.0, 0.0, 0.2);
  });
  const PhaseSummary& move = sum.phases[1];
  ASSERT_TRUE(move.settled);
  EXPECT_NEAR(*move.settling_time, 2.5, 1e-9);  // t = 4.5, not t = 3 (position alone)
  // Each band alone: the last band left decides.
  const RunSummary slow = synthetic_states(s, [](double t, MechanicalState& x) {
    x.p() = Vector3(t < 1.995 ? 0.0 : 1.0, 0.0, 1.0);
    x.n() = t < 1.995 ? kE1 : Vector3(std::cos(std::numbers::pi / 6.0), std::sin(std::numbers::pi / 6.0), 0.0);
    if (t >= 1.995 && t < 3.695) x.v() = Vector3(0.0, 0.0, 0.06);  // just outside the 0.05 m/s band
  });
  EXPECT_NEAR(*slow.phases[1].settling_time, 1.7, 1e-9);
}

TEST(RunSummary, APhaseShorterThanTheWindowIsNotJudgedNorIsTheRunItEndsIn) {
  // A 10 s run (samples to 10.00, so it ends at 10.01) whose last setpoint comes at 9.61 s: 0.4 s left.
  const Scenario s = parse_scenario(scenario_with(hover_then_end(9.61), "[verdict]\nwindow = 5.0\n"), "s.toml");
  const RunSummary sum = synthetic(
      s, [](double t) { return Vector3(t < 9.605 ? 0.0 : 1.0, 0.0, 1.0); }, [](double) { return 0.0; });
  ASSERT_EQ(sum.phases.size(), 2u);
  const PhaseSummary& end = sum.phases[1];
  EXPECT_FALSE(end.judged);
  EXPECT_EQ(end.not_judged, "not judged: 0.4 s left, the window is 5 s");
  EXPECT_FALSE(end.settled);
  EXPECT_EQ(*end.settling_time, 0.0);  // on target at once, still not judged
  EXPECT_EQ(end.steady_state_position_error, std::nullopt);
  EXPECT_TRUE(sum.phases[0].judged);
  EXPECT_EQ(sum.phases_not_judged, 1);
  EXPECT_TRUE(sum.all_phases_settled);  // the hover, the one judged phase, settled
  // The run's last 5 s window spans the hover's target and the end's: the run is not judged converged.
  EXPECT_FALSE(sum.convergence_judged);
  EXPECT_FALSE(sum.converged);
  EXPECT_EQ(sum.convergence_reason,
            "not judged: 0.4 s left, the window is 5 s: the run's last phase (\"end\", from 9.61 s) is shorter "
            "than the window");
  const nlohmann::json j = to_json(sum);
  EXPECT_EQ(j["phases"][1]["judged"], false);
  EXPECT_EQ(j["phases"][1]["verdict"], "not judged: 0.4 s left, the window is 5 s");
  EXPECT_EQ(j["phases"][1]["steady_state_position_error_m"], nullptr);
  EXPECT_EQ(j["phases"][0]["verdict"], "settled");
  EXPECT_EQ(j["phases_not_judged"], 1);
  EXPECT_EQ(j["convergence"]["worst"], nullptr);
  const std::string table = phases_table(j);
  EXPECT_NE(table.find("not judged"), std::string::npos) << table;
  EXPECT_NE(table.find("  phase 2: not judged: 0.4 s left, the window is 5 s\n"), std::string::npos) << table;
  EXPECT_NE(outcome_text(j).find("converged: no: not judged: 0.4 s left"), std::string::npos);
  EXPECT_NE(outcome_text(j).find("every judged phase settled: yes (1 not judged)"), std::string::npos);

  // The same run with a phase of exactly one window at the end is judged.
  const Scenario whole = parse_scenario(scenario_with(hover_then_end(5.01), "[verdict]\nwindow = 5.0\n"), "s.toml");
  const RunSummary judged = synthetic(
      whole, [](double t) { return Vector3(t < 5.005 ? 0.0 : 1.0, 0.0, 1.0); }, [](double) { return 0.0; });
  EXPECT_TRUE(judged.phases[1].judged);
  EXPECT_TRUE(judged.converged);
}

TEST(RunSummary, TheVerdictTableSetsTheBandsAndSummaryJsonRecordsThem) {
  const Scenario s =
      parse_scenario(scenario_with(hover_then_end(4.0),
                                   "[verdict]\nposition_band = 0.6\nangle_band_deg = 4.0\nspeed_band = 0.2\n"
                                   "angular_rate_band_deg = 10.0\nwindow = 2.0\n"),
                     "s.toml");
  // 0.5 m off the end's target throughout: inside a 0.6 m band, outside the default 2 cm.
  const RunSummary sum = synthetic(
      s, [](double t) { return Vector3(t < 3.995 ? 0.0 : 0.5, 0.0, 1.0); }, [](double) { return 3.0; });
  EXPECT_TRUE(sum.converged);
  EXPECT_EQ(sum.convergence_reason, "inside every band through the last 2 s window");
  const nlohmann::json tolerances = to_json(sum)["tolerances"];
  EXPECT_EQ(tolerances.size(), 5u);
  EXPECT_EQ(tolerances["position_m"], 0.6);
  EXPECT_NEAR(tolerances["angle_deg"].get<double>(), 4.0, 1e-14);  // kept in rad inside
  EXPECT_EQ(tolerances["speed_m_s"], 0.2);
  EXPECT_NEAR(tolerances["angular_rate_deg_s"].get<double>(), 10.0, 1e-14);
  EXPECT_EQ(tolerances["window_s"], 2.0);
  const RunSummary tight = synthetic(
      parse_scenario(scenario_with(hover_then_end(4.0), ""), "s.toml"),
      [](double t) { return Vector3(t < 3.995 ? 0.0 : 0.5, 0.0, 1.0); }, [](double) { return 3.0; });
  EXPECT_FALSE(tight.converged);
  EXPECT_EQ(tight.convergence_reason,
            "the bar is still up to 0.5 m from its setpoint in the last 3 s window (band 0.02 m)");
  EXPECT_EQ(bands_left(*tight.window_worst, tight.bands), (std::vector<std::string>{"position", "yaw"}));
}

}  // namespace
}  // namespace barsim
