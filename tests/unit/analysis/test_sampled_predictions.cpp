// The sampled loop's predictions against the real closed loop (Plant and
// VehicleControllers) of the experiment scenario at its first setpoint.
#include "core/analysis/sampled_predictions.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/analysis/delay_margin.hpp"
#include "tests/unit/analysis/real_loop.hpp"

namespace barsim {
namespace {

struct Experiment {
  Scenario s = load_scenario(BARSIM_SOURCE_DIR "/scenarios/experiment.toml");
  PoseSetpoint setpoint = s.setpoints[0].setpoint;
  SampledLoop loop =
      sampled_loop(s.model, s.control.vehicles, setpoint, s.simulation.control_period, s.analysis_lambda);
};

double yaw_of(const Vector3& n) { return std::atan2(n(1), n(0)); }

/// The largest |x - x*| of the mechanical state over the last tenth of
/// `steps` steps with the latency, from a 1 mm random tangent perturbation.
double late_deviation(const Experiment& e, int latency, int steps) {
  SystemState start = e.loop.equilibrium;
  start.x += 1e-3 * test::tangent_direction(e.s.model, start, 3);
  test::RealLoop real(e.s, e.setpoint, start, latency);
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    real.step();
    const double deviation = (real.state().x - e.loop.equilibrium.x.head<24>()).norm();
    if (k >= steps - steps / 10) worst = std::max(worst, deviation);
  }
  return worst;
}

TEST(SampledPredictions, DelayMarginSeparatesBoundedFromGrowingRuns) {
  const Experiment e;
  const DelayMargin margin = delay_margin(e.loop);
  ASSERT_TRUE(margin.steps.has_value());
  const int L = *margin.steps;
  ASSERT_GE(L, 2);
  const double rho_above = spectral_radius(discrete_loop(e.loop, L + 1).A);
  const double rho_below = spectral_radius(discrete_loop(e.loop, L - 1).A);
  EXPECT_GT(rho_above, 1.0);
  EXPECT_LT(rho_below, 1.0);
  // Long enough for the unstable mode to grow 1000-fold (at most 200 s).
  const int steps = std::min(20000, static_cast<int>(std::ceil(std::log(1000.0) / std::log(rho_above))));
  const double initial = 1e-3;
  EXPECT_LT(late_deviation(e, L - 1, steps), 0.5 * initial);
  EXPECT_GT(late_deviation(e, L + 1, steps), 20.0 * initial);
}

TEST(SampledPredictions, WindOffsetIsTheRealLoopsSteadyOffset) {
  const Experiment e;
  // A light mean wind along (1, 0.5, 0): offsets of a few cm, where the
  // linearisation holds to 0.3 % (five times these loads: 7 % off in yaw).
  Loads loads;
  loads.vehicle_force = {Vector3(0.08, 0.04, 0.0), Vector3(0.1, 0.05, 0.0)};
  loads.bar_force = Vector3(0.06, 0.03, 0.0);
  const WindOffset predicted = wind_offset(e.loop, loads);
  test::RealLoop real(e.s, e.setpoint, e.loop.equilibrium, 0);
  real.set_loads(loads);
  for (int k = 0; k < 15000; ++k) real.step();  // 150 s: the slowest mode decays by e^-30
  const Vector3 offset = real.state().p() - e.setpoint.p_W;
  EXPECT_GT(predicted.position_m, 0.02);
  EXPECT_LT((offset - predicted.bar_offset_m).norm(), 0.01 * predicted.position_m);
  EXPECT_GT(std::abs(predicted.yaw_rad), 1e-3);
  EXPECT_NEAR(yaw_of(real.state().n()) - e.setpoint.yaw, predicted.yaw_rad, 0.01 * std::abs(predicted.yaw_rad));
  EXPECT_LT(std::abs(offset(2)), 0.05 * predicted.position_m);  // the integrators hold the heights
}

/// The sample std of the bar's position (sqrt of the trace of its
/// covariance) and yaw over a run of `steps` steps with the noise.
NoiseResponse sampled_spread(const Experiment& e, const MeasurementNoise& noise, int latency, int steps) {
  test::RealLoop real(e.s, e.setpoint, e.loop.equilibrium, latency);
  real.set_noise(noise, 11);
  double position = 0.0, yaw = 0.0;
  for (int k = 0; k < steps; ++k) {
    real.step();
    position += (real.state().p() - e.setpoint.p_W).squaredNorm();
    yaw += std::pow(yaw_of(real.state().n()) - e.setpoint.yaw, 2);
  }
  return {std::sqrt(position / steps), std::sqrt(yaw / steps)};
}

TEST(SampledPredictions, NoiseResponseIsTheRealLoopsSpread) {
  const Experiment e;
  MeasurementNoise noise;
  noise.position_m = 0.01;
  noise.velocity_m_s = 0.02;
  noise.angle_rad = 0.005;
  noise.angular_rate_rad_s = 0.01;
  const int steps = 200000;  // 2000 s
  // A sample variance over T of a process whose correlation decays as
  // exp(-t / tau) has a relative standard error of about sqrt(2 tau / T),
  // its square root half that; tau of the loop's slowest mode bounds every
  // mode's. Three standard errors:
  const double h = e.s.simulation.control_period;
  const double tau = -h / std::log(spectral_radius(discrete_loop(e.loop, 0).A));
  const double tolerance = 3.0 * std::sqrt(tau / (2.0 * steps * h));
  ASSERT_LT(tolerance, 0.15);
  for (const int latency : {0, 10}) {
    const std::optional<NoiseResponse> predicted = noise_response(e.loop, noise, latency);
    ASSERT_TRUE(predicted.has_value());
    const NoiseResponse sampled = sampled_spread(e, noise, latency, steps);
    EXPECT_NEAR(sampled.position_std_m, predicted->position_std_m, tolerance * predicted->position_std_m) << latency;
    EXPECT_NEAR(sampled.yaw_std_rad, predicted->yaw_std_rad, tolerance * predicted->yaw_std_rad) << latency;
  }
  // The latency spreads the bar more (the loop's damping falls).
  EXPECT_GT(noise_response(e.loop, noise, 10)->position_std_m, noise_response(e.loop, noise, 0)->position_std_m);
}

TEST(SampledPredictions, NothingWithoutNoiseOrLoadsAndNoSpreadOfAnUnstableLoop) {
  const Experiment e;
  EXPECT_EQ(wind_offset(e.loop, Loads{}).position_m, 0.0);
  EXPECT_EQ(noise_response(e.loop, MeasurementNoise{}, 0)->position_std_m, 0.0);
  EXPECT_FALSE(noise_response(e.loop, MeasurementNoise{0.01, 0.0, 0.0, 0.0}, *delay_margin(e.loop).steps).has_value());
}

}  // namespace
}  // namespace barsim
