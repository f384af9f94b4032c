// The steady offset under constant loads and the stationary covariance under
// white measurement noise of the linearised sampled closed loop. No equation
// of the paper: linear algebra on the loop of sampled_loop.cpp (a linear
// solve, the discrete Lyapunov equation).

#include "core/analysis/sampled_predictions.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace barsim {
namespace {

Eigen::VectorXd load_vector(const Loads& loads) {
  Eigen::VectorXd d(kLoadInputs);
  d << loads.vehicle_force[0], loads.vehicle_force[1], loads.bar_force, loads.bar_torque;
  return d;
}

/// d psi / d n at n (psi = atan2(n_y, n_x)).
Eigen::RowVector3d yaw_gradient(const Vector3& n) {
  const double horizontal = n(0) * n(0) + n(1) * n(1);
  return Eigen::RowVector3d(-n(1), n(0), 0.0) / horizontal;
}

/// The rows of s holding p (3) and n (3).
Eigen::MatrixXd pose_rows(const DiscreteLoop& d) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, d.A.rows());
  for (int a = 0; a < 3; ++a) {
    S(a, d.row[static_cast<size_t>(state_index::kP + a)]) = 1.0;
    S(3 + a, d.row[static_cast<size_t>(state_index::kN + a)]) = 1.0;
  }
  return S;
}

Eigen::VectorXd noise_variances(const std::array<MeasurementNoise, kVehicles>& noise) {
  Eigen::VectorXd w(kNoiseInputs);
  for (int j = 0; j < kVehicles; ++j) {
    const MeasurementNoise& n = noise[static_cast<size_t>(j)];
    const double p = n.position_m * n.position_m, v = n.velocity_m_s * n.velocity_m_s, a = n.angle_rad * n.angle_rad,
                 r = n.angular_rate_rad_s * n.angular_rate_rad_s;
    w.segment(kNoisePerVehicle * j, kNoisePerVehicle) << p, p, p, v, v, v, a, a, a, r;
  }
  return w;
}

}  // namespace

WindOffset wind_offset(const SampledLoop& loop, const Loads& steady_loads) {
  const DiscreteLoop d = discrete_loop(loop, 0);
  if (spectral_radius(d.A) >= 1.0) {
    throw std::domain_error("the sampled loop is unstable: it has no steady offset under constant loads");
  }
  const Eigen::Index n = d.A.rows();
  const Eigen::VectorXd s =
      (Eigen::MatrixXd::Identity(n, n) - d.A).partialPivLu().solve(d.B_loads * load_vector(steady_loads));
  const Eigen::VectorXd pose = pose_rows(d) * s;
  WindOffset out;
  out.bar_offset_m = pose.head<3>();
  out.position_m = out.bar_offset_m.norm();
  out.yaw_rad = yaw_gradient(loop.equilibrium.n()) * pose.tail<3>();
  return out;
}

Eigen::MatrixXd discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  Eigen::MatrixXd P = Q;
  Eigen::MatrixXd Ak = A;
  // After k doublings P sums A^i Q A'^i for i < 2^k; 64 doublings reach any
  // spectral radius below 1 - 1e-17.
  for (int k = 0; k < 64; ++k) {
    P += Ak * P * Ak.transpose();
    Ak = Ak * Ak;
    if (Ak.cwiseAbs().maxCoeff() < 1e-16) return P;
  }
  throw std::domain_error(
      fmt::format("the discrete Lyapunov equation of {} states did not converge: is the loop stable?", A.rows()));
}

std::optional<NoiseResponse> noise_response(const SampledLoop& loop, const MeasurementNoise& noise, int latency_steps) {
  return noise_response(loop, {noise, noise}, latency_steps);
}

std::optional<NoiseResponse> noise_response(const SampledLoop& loop,
                                            const std::array<MeasurementNoise, kVehicles>& noise, int latency_steps) {
  const DiscreteLoop d = discrete_loop(loop, latency_steps);
  if (spectral_radius(d.A) >= 1.0) return std::nullopt;
  const Eigen::MatrixXd Q = d.B_noise * noise_variances(noise).asDiagonal() * d.B_noise.transpose();
  const Eigen::MatrixXd S = pose_rows(d);
  const Eigen::MatrixXd pose_covariance = S * discrete_lyapunov(d.A, Q) * S.transpose();
  const Eigen::RowVector3d c = yaw_gradient(loop.equilibrium.n());
  NoiseResponse out;
  out.position_std_m = std::sqrt(pose_covariance.topLeftCorner<3, 3>().trace());
  out.yaw_std_rad = std::sqrt(std::max(0.0, (c * pose_covariance.bottomRightCorner<3, 3>() * c.transpose())(0)));
  return out;
}

}  // namespace barsim
