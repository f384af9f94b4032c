// What the sampled closed loop (sampled_loop.hpp) predicts of an imperfect
// world, from its linearisation at a setpoint's equilibrium: the steady
// offset of the bar under constant loads (the mean wind's drag) and the
// stationary spread of the bar's pose under white measurement noise.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/analysis/sampled_loop.hpp"
#include "core/model/dynamics.hpp"

namespace barsim {

/// The steady offset of the bar from its setpoint under constant loads.
struct WindOffset {
  Vector3 bar_offset_m = Vector3::Zero();  ///< delta p [m]
  double position_m = 0.0;                 ///< |delta p| [m]
  double yaw_rad = 0.0;                    ///< delta psi, the change of atan2(n_y, n_x) [rad]
};

/// The steady state of the linearised loop under the constant loads
/// (disturbances only: vehicle_force holds no thrust), with the latency of
/// no effect on it: delta s = (I - A)^-1 B_loads d. Vertical integrators
/// return the vehicles to their heights; horizontal offsets remain. Throws
/// std::domain_error when the loop is unstable (no steady state to reach).
WindOffset wind_offset(const SampledLoop& loop, const Loads& steady_loads);

/// White Gaussian noise on what each vehicle's law reads, independent per
/// vehicle, per component and per step (standard deviations).
struct MeasurementNoise {
  double position_m = 0.0;          ///< on the vehicle's position, each axis [m]
  double velocity_m_s = 0.0;        ///< on the vehicle's velocity, each axis [m/s]
  double angle_rad = 0.0;           ///< each component of a small rotation phi of n (n read as n + phi x n) [rad]
  double angular_rate_rad_s = 0.0;  ///< on the bar's yaw rate e3' w [rad/s]
};

struct NoiseResponse {
  double position_std_m = 0.0;  ///< sqrt(trace Cov(p)) of the bar's centre at the sample instants [m]
  double yaw_std_rad = 0.0;     ///< std of the bar's yaw atan2(n_y, n_x) [rad]
};

/// The stationary covariance P = A P A' + B W B' of the sampled loop with
/// the latency (discrete Lyapunov equation), read at the bar's position and
/// yaw; nothing when the loop is unstable.
std::optional<NoiseResponse> noise_response(const SampledLoop& loop,
                                            const std::array<MeasurementNoise, kVehicles>& noise, int latency_steps);
/// The same with one noise for both vehicles' sensors.
std::optional<NoiseResponse> noise_response(const SampledLoop& loop, const MeasurementNoise& noise, int latency_steps);

/// The solution of P = A P A' + Q for a stable A (spectral radius < 1), by
/// the doubling iteration P <- P + A_k P A_k', A_k <- A_k^2.
Eigen::MatrixXd discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace barsim
