// What the sampled closed loop (core/analysis/sampled_loop.hpp) predicts at
// each setpoint of a scenario, and the worst over them: the delay margin,
// the steady offset under the mean wind's loads and the spread under
// measurement noise. `barsim analyze` reports it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/delay_margin.hpp"
#include "core/analysis/sampled_predictions.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim {

/// The imperfections the predictions are about.
struct ImperfectWorld {
  int latency_steps = 0;                            ///< measurement latency [control periods] of the noise response
  std::array<MeasurementNoise, kVehicles> noise{};  ///< each vehicle's sensor's
  /// Why the noise response is not predicted although there is noise (a
  /// sensor the sampled loop does not model); empty when it is.
  std::string noise_not_modelled;
  /// The constant loads on the vehicles and the bar at rest at a setpoint
  /// (the mean wind's drag); none when empty.
  std::function<Loads(const PoseSetpoint&)> steady_loads;
};

/// One setpoint's predictions.
struct SetpointPredictions {
  std::uint32_t sequence = 0;
  DelayMargin delay;
  std::optional<WindOffset> wind;      ///< nothing when the sampled loop is unstable
  std::optional<NoiseResponse> noise;  ///< nothing when unstable with the latency
};

struct SampledStudy {
  double period = 0.0;  ///< h [s]
  int latency_steps = 0;
  std::vector<SetpointPredictions> setpoints;
  /// The worst over the setpoints: the smallest delay margin (nothing: none
  /// within kDelayMarginCap anywhere), the largest offset and spread
  /// (nothing: some setpoint has none, its loop being unstable).
  std::optional<int> delay_margin_steps;
  std::optional<WindOffset> worst_wind;  ///< the largest |delta p|; yaw_rad the largest |delta psi|
  std::optional<NoiseResponse> worst_noise;
  std::string noise_not_modelled;  ///< ImperfectWorld's: why there is no noise response
};

/// The predictions at the given setpoints (numbered `sequences`, as the
/// timeline numbers them). Setpoints of equal pitch and normal force share
/// a delay margin and a noise response (invariance of companion eq. 28,
/// Remark 13: isotropic noise rotates with the setpoint's yaw).
SampledStudy sampled_study(const Scenario& scenario, const std::vector<PoseSetpoint>& setpoints,
                           const std::vector<std::uint32_t>& sequences, const ImperfectWorld& world);

/// The imperfections the scenario configures: the drag of its mean wind
/// ([wind] velocity, core/model/drag.hpp's steady_wind_loads at each
/// setpoint's equilibrium pose), each sensor's noise and the larger of the
/// two latencies ([sensing]). The noise response models sensors that sample
/// at the control rate and measure their velocities (estimator "none");
/// another sensor's noise is named in noise_not_modelled. The scenario must
/// outlive the result.
ImperfectWorld imperfect_world(const Scenario& scenario);

}  // namespace barsim
