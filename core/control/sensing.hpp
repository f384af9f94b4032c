// What one vehicle's sensor measures of the plant's state, and how
// (docs/model.md, "Sensing"): a sample rate that divides the control rate,
// a latency of whole control periods, white Gaussian noise and fixed biases
// on the pose, and an estimator of the rates. The defaults are an exact,
// instant sensor: the law sees the plant's state itself.
#pragma once

#include <cstdint>

#include "core/model/linalg.hpp"

namespace barsim {

/// Where the law's velocities come from.
enum class RateEstimator {
  kNone,              ///< measured, with velocity_noise and angular_rate_noise
  kFiniteDifference,  ///< differences of successive measured poses over the sample period
  kKalman,            ///< a constant-velocity Kalman filter per position axis and on the bar's yaw
};

struct SensingSettings {
  int period_steps = 1;                     ///< control periods per sample, (1/h) / rate
  int latency_steps = 0;                    ///< control periods between a sample and its use
  double position_noise = 0.0;              ///< std of the noise on each position axis [m]
  double angle_noise = 0.0;                 ///< std of each axis of the small rotation applied to n [rad]
  double velocity_noise = 0.0;              ///< std of the noise on each velocity axis [m/s]
  double angular_rate_noise = 0.0;          ///< std of the noise on each axis of w [rad/s]
  Vector3 position_bias = Vector3::Zero();  ///< added to every measured position [m]
  double angle_bias = 0.0;                  ///< a fixed yaw of n about e3 [rad]
  RateEstimator estimator = RateEstimator::kNone;
  double process_noise = 1.0;  ///< the Kalman filter's white acceleration std q [m/s^2] (rad/s^2 for the yaw)

  /// The law sees the plant's state unchanged.
  bool exact() const {
    return period_steps == 1 && latency_steps == 0 && position_noise == 0.0 && angle_noise == 0.0 &&
           velocity_noise == 0.0 && angular_rate_noise == 0.0 && position_bias.isZero(0.0) && angle_bias == 0.0 &&
           estimator == RateEstimator::kNone;
  }
};

/// What a vehicle's law was given of the state (the measured values a
/// command was computed from, recorded in trajectory.csv).
struct Measurement {
  Vector3 p_vehicle = Vector3::Zero();  ///< its own position [m]
  Vector3 v_vehicle = Vector3::Zero();  ///< its own velocity [m/s]
  Vector3 n = kE1;                      ///< the bar's direction (unit)
  double yaw_rate = 0.0;                ///< e3' w [rad/s]
};

}  // namespace barsim
