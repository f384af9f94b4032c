// The scenario's imperfections reach the sampled loop's predictions, and the
// predictions agree with the simulated loop: the experiment in a steady wind
// settles where the wind offset says.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/run/closed_loop.hpp"
#include "core/study/sampled_study.hpp"

namespace barsim {
namespace {

/// The experiment with drag on both vehicles and the bar, in a 3 m/s wind
/// that blows at 30 deg to the bar, for the 50 s of its first setpoint.
std::string windy_experiment() {
  std::ifstream file(BARSIM_SOURCE_DIR "/scenarios/experiment.toml");
  std::stringstream text;
  text << file.rdbuf();
  std::string s = text.str();
  const auto after = [&](const std::string& anchor, const std::string& insert) {
    const size_t at = s.find(anchor);
    ASSERT_NE(at, std::string::npos) << anchor;
    s.insert(s.find('\n', at) + 1, insert);
  };
  after("attachment = 1.0", "drag = 0.2\n");
  after("attachment = -1.0", "drag = 0.05\ndrag_model = \"quadratic\"\n");
  after("inertia = 1.2933333333333334", "length = 2.0\ndrag_per_length = 0.04\n");
  s.replace(s.find("duration = 130.0"), 16, "duration = 50.0");
  s.resize(s.find("[[timeline.setpoint]]", s.find("[[timeline.setpoint]]") + 1));  // the hover only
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
