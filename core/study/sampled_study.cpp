// The sampled loop's predictions at each setpoint of a scenario and the
// worst over them (no equation of its own: it calls core/analysis).

#include "core/study/sampled_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/model/drag.hpp"
#include "core/model/equilibrium.hpp"

namespace barsim {
namespace {

/// What depends only on the setpoint's pitch and normal force.
struct SharedPredictions {
  DelayMargin delay;
  std::optional<NoiseResponse> noise;
};

void take_worst(SampledStudy& study) {
  bool every_wind = true, every_noise = true;
  for (const SetpointPredictions& p : study.setpoints) {
    if (p.delay.steps && (!study.delay_margin_steps || *p.delay.steps < *study.delay_margin_steps)) {
      study.delay_margin_steps = p.delay.steps;
    }
    every_wind = every_wind && p.wind.has_value();
    every_noise = every_noise && p.noise.has_value();
  }
  if (every_wind && !study.setpoints.empty()) {
    WindOffset worst;
    for (const SetpointPredictions& p : study.setpoints) {
      if (p.wind->position_m >= worst.position_m) {
        worst.position_m = p.wind->position_m;
        worst.bar_offset_m = p.wind->bar_offset_m;
      }
      worst.yaw_rad = std::max(worst.yaw_rad, std::abs(p.wind->yaw_rad));
    }
    study.worst_wind = worst;
  }
  if (every_noise && !study.setpoints.empty()) {
    NoiseResponse worst;
    for (const SetpointPredictions& p : study.setpoints) {
      worst.position_std_m = std::max(worst.position_std_m, p.noise->position_std_m);
      worst.yaw_std_rad = std::max(worst.yaw_std_rad, p.noise->yaw_std_rad);
    }
    study.worst_noise = worst;
  }
}

}  // namespace

SampledStudy sampled_study(const Scenario& scenario, const std::vector<PoseSetpoint>& setpoints,
                           const std::vector<std::uint32_t>& sequences, const ImperfectWorld& world) {
  SampledStudy study;
  study.period = scenario.simulation.control_period;
  study.latency_steps = world.latency_steps;
  study.noise_not_modelled = world.noise_not_modelled;
  std::map<std::pair<double, double>, SharedPredictions> shared;
  for (size_t i = 0; i < setpoints.size(); ++i) {
    const PoseSetpoint& setpoint = setpoints[i];
    const SampledLoop loop = sampled_loop(scenario.model, scenario.believed, scenario.control.vehicles, setpoint,
                                          study.period, scenario.analysis_lambda);
    const auto key = std::make_pair(setpoint.pitch, setpoint.normal_force);
    if (!shared.contains(key)) {
      const bool modelled = world.noise_not_modelled.empty();
      shared[key] = SharedPredictions{delay_margin(loop),
                                      modelled ? noise_response(loop, world.noise, world.latency_steps) : std::nullopt};
    }
    SetpointPredictions p;
    p.sequence = sequences[i];
    p.delay = shared[key].delay;
    p.noise = shared[key].noise;
    if (p.delay.spectral_radius_without_latency < 1.0) {
      p.wind = wind_offset(loop, world.steady_loads ? world.steady_loads(setpoint) : Loads{});
    }
    study.setpoints.push_back(p);
  }
  take_worst(study);
  return study;
}

ImperfectWorld imperfect_world(const Scenario& scenario) {
  ImperfectWorld world;
  if (scenario.simulation.wind.mean != Vector3::Zero()) {
    world.steady_loads = [&scenario](const PoseSetpoint& setpoint) {
      const MechanicalState x = equilibrium_state(scenario.model, setpoint, {0.0, 0.0}).mechanical();
      return steady_wind_loads(scenario.simulation.drag, scenario.simulation.wind.mean, x);
    };
  }
  for (int j = 0; j < kVehicles; ++j) {
    const SensingSettings& sensing = scenario.simulation.sensing[static_cast<size_t>(j)];
    world.latency_steps = std::max(world.latency_steps, sensing.latency_steps);
    world.noise[static_cast<size_t>(j)] = MeasurementNoise{sensing.position_noise, sensing.velocity_noise,
                                                           sensing.angle_noise, sensing.angular_rate_noise};
    const bool noisy = sensing.position_noise > 0.0 || sensing.angle_noise > 0.0 || sensing.velocity_noise > 0.0 ||
                       sensing.angular_rate_noise > 0.0;
    if (noisy && (sensing.estimator != RateEstimator::kNone || sensing.period_steps != 1)) {
      world.noise_not_modelled = fmt::format(
          "vehicle {}'s sensor {}: the prediction models sensors that sample every control period and measure "
          "their velocities (estimator = \"none\")",
          j + 1, sensing.period_steps != 1 ? "samples slower than the control rate" : "estimates its velocities");
    }
  }
  return world;
}

}  // namespace barsim
