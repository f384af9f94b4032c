// The scenario's imperfections reach the sampled loop's predictions, and the
// predictions agree with the simulated loop: the experiment in a steady wind
// settles where the wind offset says.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/run/closed_loop.hpp"
#include "core/study/sampled_study.hpp"

namespace barsim {
namespace {

/// The experiment's first setpoint (the hover), for `duration` seconds.
std::string hover(const std::string& duration) {
  std::ifstream file(BARSIM_SOURCE_DIR "/scenarios/experiment.toml");
  std::stringstream text;
  text << file.rdbuf();
  std::string s = text.str();
  s.replace(s.find("duration = 130.0"), 16, "duration = " + duration);
  s.resize(s.find("[[timeline.setpoint]]", s.find("[[timeline.setpoint]]") + 1));
  return s;
}

/// The bar's distance from the setpoint and yaw error over a run.
struct Excursions {
  std::vector<double> position_m, yaw_rad;
  double last_position_m = 0.0;
};

Excursions fly(const Scenario& s, double after_s) {
  const PoseSetpoint sp = s.setpoints.front().setpoint;
  Excursions out;
  ClosedLoopSimulation loop(s);
  const auto fault = loop.run([&](const StepRecord& r) {
    out.last_position_m = (r.x.p() - sp.p_W).norm();
    if (r.t < after_s) return;
    out.position_m.push_back(out.last_position_m);
    out.yaw_rad.push_back(std::remainder(std::atan2(r.x.n()(1), r.x.n()(0)) - sp.yaw, 2.0 * M_PI));
  });
  EXPECT_FALSE(fault.has_value()) << fault->message;
  return out;
}

double rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (const double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

const std::string kSensing =
    "[sensing]\nposition_noise = 0.002\nvelocity_noise = 0.02\nangle_noise = 0.002\nangular_rate_noise = 0.01\n";

TEST(ImperfectWorld, TheSimulatedSpreadUnderSensingNoiseIsThePredictedOne) {
  const Scenario s = parse_scenario(hover("1000.0") + kSensing + "latency = 0.03\n", "noisy.toml");
  const ImperfectWorld world = imperfect_world(s);
  EXPECT_EQ(world.latency_steps, 3);
  EXPECT_EQ(world.noise[1].angle_rad, 0.002);
  const SampledStudy study = sampled_study(s, {s.setpoints.front().setpoint}, {1}, world);
  ASSERT_TRUE(study.worst_noise.has_value());
  const Excursions e = fly(s, 50.0);
  // 950 s of a loop whose slowest mode decays in 5 s: some 100 independent
  // stretches, so a standard deviation is known to about 7 %; 20 % is three
  // of those.
  EXPECT_NEAR(rms(e.position_m), study.worst_noise->position_std_m, 0.2 * study.worst_noise->position_std_m);
  EXPECT_NEAR(rms(e.yaw_rad), study.worst_noise->yaw_std_rad, 0.2 * study.worst_noise->yaw_std_rad);
}

TEST(ImperfectWorld, ANoiseTheSampledLoopDoesNotModelIsSaidSo) {
  const Scenario s = parse_scenario(hover("10.0") + kSensing + "estimator = \"kalman\"\n", "kalman.toml");
  EXPECT_NE(imperfect_world(s).noise_not_modelled.find("estimates its velocities"), std::string::npos);
}

TEST(ImperfectWorld, LatencyOneStepUnderTheMarginStaysBoundedAndOneOverGrows) {
  const Scenario ideal = parse_scenario(hover("10.0"), "ideal.toml");
  const SampledStudy study = sampled_study(ideal, {ideal.setpoints.front().setpoint}, {1}, ImperfectWorld{});
  ASSERT_TRUE(study.delay_margin_steps.has_value());
  const int margin = *study.delay_margin_steps;
  const auto with_latency = [&](int steps) {
    // Every body pushed a little, so that every mode of the loop starts
    // excited, then the latency's own motion for 60 s.
    std::string text = hover("60.0");
    text.replace(text.find("integrators = \"equilibrium\""), 28,
                 "integrators = \"equilibrium\"\nbar_velocity = [0.05, -0.03, 0.02]\n"
                 "bar_angular_velocity = [0.0, 0.0, 0.05]\n");
    return parse_scenario(text + fmt::format("[sensing]\nlatency = {}\n", 0.01 * steps) +
                              "[[initial.vehicle]]\nid = 1\nvelocity = [0.05, 0.1, -0.05]\n"
                              "[[initial.vehicle]]\nid = 2\nvelocity = [-0.1, 0.05, 0.05]\n",
                          "late.toml");
  };
  const auto largest = [](const std::vector<double>& x, size_t from, size_t to) {
    return *std::max_element(x.begin() + static_cast<std::ptrdiff_t>(from),
                             x.begin() + static_cast<std::ptrdiff_t>(to));
  };
  const Excursions under = fly(with_latency(margin - 1), 0.0);
  const Excursions over = fly(with_latency(margin + 1), 0.0);
  const size_t n = under.position_m.size();  // 6001 samples: compare the first and the last 10 s
  EXPECT_LT(largest(under.position_m, n - 1000, n), 0.5 * largest(under.position_m, 0, 1000));
  EXPECT_GT(largest(over.position_m, n - 1000, n), 2.0 * largest(over.position_m, 0, 1000));
}

/// The experiment with drag on both vehicles and the bar, in a 3 m/s wind
/// that blows at 30 deg to the bar, for the 50 s of its first setpoint.
std::string windy_experiment() {
  std::string s = hover("50.0");
  const auto after = [&](const std::string& anchor, const std::string& insert) {
    const size_t at = s.find(anchor);
    ASSERT_NE(at, std::string::npos) << anchor;
    s.insert(s.find('\n', at) + 1, insert);
  };
  after("attachment = 1.0", "drag = 0.2\n");
  after("attachment = -1.0", "drag = 0.05\ndrag_model = \"quadratic\"\n");
  after("inertia = 1.2933333333333334", "length = 2.0\ndrag_per_length = 0.04\n");
  s += "\n[wind]\nvelocity = [1.5, 2.598076211353316, 0.0]\n";
  return s;
}

TEST(ImperfectWorld, TheMeanWindsDragIsTheSteadyLoad) {
  const Scenario s = parse_scenario(windy_experiment(), "windy.toml");
  const ImperfectWorld world = imperfect_world(s);
  ASSERT_TRUE(world.steady_loads);
  const Loads loads = world.steady_loads(s.setpoints.front().setpoint);
  EXPECT_NEAR(loads.vehicle_force[0].x(), 0.2 * 1.5, 1e-12) << "linear: c w";
  EXPECT_NEAR(loads.vehicle_force[1].y(), 0.05 * 3.0 * 2.598076211353316, 1e-12) << "quadratic: c |w| w";
  // The bar lies along y (yaw 90 deg): only the wind's x component is crosswise.
  EXPECT_NEAR(loads.bar_force.x(), 0.04 * 2.0 * 1.5, 1e-12);
  EXPECT_NEAR(loads.bar_force.y(), 0.0, 1e-12);
  EXPECT_FALSE(imperfect_world(load_scenario(BARSIM_SOURCE_DIR "/scenarios/experiment.toml")).steady_loads)
      << "still air: no load";
}

TEST(ImperfectWorld, TheSimulatedLoopSettlesAtThePredictedWindOffset) {
  const Scenario s = parse_scenario(windy_experiment(), "windy.toml");
  const PoseSetpoint sp = s.setpoints.front().setpoint;
  const SampledStudy study = sampled_study(s, {sp}, {1}, imperfect_world(s));
  ASSERT_TRUE(study.worst_wind.has_value());
  EXPECT_GT(study.worst_wind->position_m, 0.05) << "a 3 m/s wind pushes the bar by centimetres";
  MechanicalState last;
  ClosedLoopSimulation loop(s);
  ASSERT_FALSE(loop.run([&](const StepRecord& r) { last = r.x; }).has_value());
  const double offset = (last.p() - sp.p_W).norm();
  const double yaw = std::remainder(std::atan2(last.n()(1), last.n()(0)) - sp.yaw, 2.0 * M_PI);
  // The linearisation against the nonlinear loop: within 2 % (the offset is
  // small against the cables, the yaw change a few degrees).
  EXPECT_NEAR(offset, study.worst_wind->position_m, 0.02 * study.worst_wind->position_m);
  EXPECT_NEAR(std::abs(yaw), std::abs(study.worst_wind->yaw_rad), 0.02 * std::abs(study.worst_wind->yaw_rad) + 1e-4);
}

}  // namespace
}  // namespace barsim
