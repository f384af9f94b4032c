// The sampled loop's predictions over a timeline: one per setpoint, the
// worst over them, shared by setpoints of equal pitch and normal force, and
// none where the sampled loop is unstable.
#include "core/study/sampled_study.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace barsim {
namespace {

Scenario data(const std::string& name) { return load_scenario(BARSIM_SOURCE_DIR "/tests/data/" + name); }

struct Timeline {
  std::vector<PoseSetpoint> setpoints;
  std::vector<std::uint32_t> sequences;
};

Timeline timeline_of(const Scenario& s) {
  Timeline t;
  for (size_t i = 0; i < s.setpoints.size(); ++i) {
    t.setpoints.push_back(s.setpoints[i].setpoint);
    t.sequences.push_back(static_cast<std::uint32_t>(i + 1));
  }
  return t;
}

TEST(SampledStudy, TheWorstIsTakenOverTheSetpoints) {
  const Scenario s = data("stable.toml");
  const Timeline t = timeline_of(s);
  ImperfectWorld world;
  world.noise[0].position_m = world.noise[1].position_m = 0.01;
  // A load along x: its offset depends on the bar's yaw at each setpoint.
  world.steady_loads = [](const PoseSetpoint& p) {
    Loads loads;
    loads.bar_force = Vector3(0.1, 0.0, 0.0) * (1.0 + std::abs(std::sin(p.yaw)));
    return loads;
  };
  const SampledStudy study = sampled_study(s, t.setpoints, t.sequences, world);
  ASSERT_EQ(study.setpoints.size(), t.setpoints.size());
  double largest_offset = 0.0, largest_spread = 0.0;
  int smallest_margin = 1000;
  for (const SetpointPredictions& p : study.setpoints) {
    ASSERT_TRUE(p.wind && p.noise && p.delay.steps);
    largest_offset = std::max(largest_offset, p.wind->position_m);
    largest_spread = std::max(largest_spread, p.noise->position_std_m);
    smallest_margin = std::min(smallest_margin, *p.delay.steps);
  }
  EXPECT_EQ(study.worst_wind->position_m, largest_offset);
  EXPECT_EQ(study.worst_noise->position_std_m, largest_spread);
  EXPECT_EQ(*study.delay_margin_steps, smallest_margin);
  EXPECT_GT(largest_offset, 0.0);
  EXPECT_GT(largest_spread, 0.0);
  EXPECT_NE(study.setpoints[0].wind->position_m, study.setpoints[2].wind->position_m);  // the yaw matters to the load
}

TEST(SampledStudy, LevelSetpointsShareTheirMarginAndSpreadByInvariance) {
  // Setpoints 1 and 3 of stable.toml differ in position and yaw only: the
  // predictions the study shares between them are the same computed apart.
  const Scenario s = data("stable.toml");
  const MeasurementNoise noise{0.01, 0.02, 0.005, 0.01};
  const auto loop_at = [&](int k) {
    return sampled_loop(s.model, s.control.vehicles, s.setpoints[static_cast<size_t>(k)].setpoint,
                        s.simulation.control_period, s.analysis_lambda);
  };
  const SampledLoop first = loop_at(0), third = loop_at(2);
  EXPECT_EQ(delay_margin(first).steps, delay_margin(third).steps);
  const NoiseResponse a = *noise_response(first, noise, 5), b = *noise_response(third, noise, 5);
  EXPECT_NEAR(a.position_std_m, b.position_std_m, 1e-9 * a.position_std_m);
  EXPECT_NEAR(a.yaw_std_rad, b.yaw_std_rad, 1e-9 * a.yaw_std_rad);
}

TEST(SampledStudy, AnUnstableSetpointHasMarginZeroAndNoOffsetNorSpread) {
  const Scenario s = data("unstable-later.toml");
  const Timeline t = timeline_of(s);
  const SampledStudy study = sampled_study(s, t.setpoints, t.sequences, ImperfectWorld{});
  EXPECT_EQ(study.delay_margin_steps, 0);
  EXPECT_FALSE(study.setpoints.back().wind.has_value());
  EXPECT_FALSE(study.worst_wind.has_value());
  EXPECT_FALSE(study.worst_noise.has_value());
  EXPECT_GT(*study.setpoints.front().delay.steps, 0);
}

}  // namespace
}  // namespace barsim
