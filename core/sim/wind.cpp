// Mean wind and Dryden turbulence after MIL-F-8785C (the shaping filters
// H_u, H_v of wind.hpp), each filter sampled exactly at the control step:
// Phi = exp(A h) and the step's noise covariance Q_d by Van Loan's method
// (C. F. Van Loan, "Computing integrals involving the matrix exponential",
// IEEE TAC 23(3), 1978), the start drawn from the stationary covariance (the
// continuous Lyapunov equation A P + P A' + B q B' = 0). No equation of the
// papers (docs/model.md, "Drag and wind").

#include "core/sim/wind.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/model/random_stream.hpp"

namespace barsim {
namespace {

/// Two-sided intensity of white noise of unit one-sided spectral density in
/// omega [rad/s]: E[eta(t) eta(t')] = pi delta(t - t'), the convention under
/// which MIL-F-8785C's spectra Phi(omega) = |H(j omega)|^2 integrate over
/// omega in [0, inf) to sigma^2.
constexpr double kNoiseIntensity = std::numbers::pi;

/// F with F F' = covariance (symmetric, positive semi-definite): by its
/// eigen-decomposition, which a nearly singular covariance (a step much
/// shorter than the filter's time scale) does not break.
template <int N>
Eigen::Matrix<double, N, N> square_root(const Eigen::Matrix<double, N, N>& covariance) {
  const Eigen::Matrix<double, N, N> symmetric = 0.5 * (covariance + covariance.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eigen(symmetric);
  const Eigen::Matrix<double, N, 1> roots = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eigen.eigenvectors() * roots.asDiagonal();
}

template <int N>
SampledFilter<N> sampled(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, 1>& B,
                         const Eigen::Matrix<double, 1, N>& C, double h) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix BqB = kNoiseIntensity * B * B.transpose();
  // Van Loan: exp([[-A, B q B'], [0, A']] h) = [[., G], [0, Phi']], Q_d = Phi G.
  Eigen::Matrix<double, 2 * N, 2 * N> M = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  M.template topLeftCorner<N, N>() = -A * h;
  M.template topRightCorner<N, N>() = BqB * h;
  M.template bottomRightCorner<N, N>() = A.transpose() * h;
  const Eigen::Matrix<double, 2 * N, 2 * N> E = M.exp();
  SampledFilter<N> f;
  f.transition = E.template bottomRightCorner<N, N>().transpose();
  f.noise = square_root<N>(f.transition * E.template topRightCorner<N, N>());
  // Stationary P: (I kron A + A kron I) vec(P) = -vec(B q B').
  const Matrix I = Matrix::Identity();
  Eigen::Matrix<double, N * N, N * N> lyapunov;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      lyapunov.template block<N, N>(i * N, j * N) = I(i, j) * A + A(i, j) * I;
    }
  }
  const Eigen::Matrix<double, N * N, 1> p =
      lyapunov.partialPivLu().solve(-Eigen::Map<const Eigen::Matrix<double, N * N, 1>>(BqB.data()));
  f.stationary = square_root<N>(Eigen::Map<const Matrix>(p.data()));
  f.output = C;
  return f;
}

void check_filter(double speed, double sigma, double length, double step) {
  if (!(speed > 0.0) || !(sigma >= 0.0) || !(length > 0.0) || !(step > 0.0)) {
    throw std::invalid_argument(
        fmt::format("Dryden filter with V = {} m/s, sigma = {} m/s, L = {} m, h = {} s: "
                    "expected V > 0, sigma >= 0, L > 0 and h > 0",
                    speed, sigma, length, step));
  }
}

}  // namespace

SampledFilter<1> dryden_along_wind(double speed, double sigma, double length, double step) {
  check_filter(speed, sigma, length, step);
  const double T = length / speed;
  const double K = sigma * std::sqrt(2.0 * length / (std::numbers::pi * speed));
  // K / (1 + T s) = (K / T) / (s + 1/T).
  return sampled<1>(Eigen::Matrix<double, 1, 1>(-1.0 / T), Eigen::Matrix<double, 1, 1>(1.0),
                    Eigen::Matrix<double, 1, 1>(K / T), step);
}

SampledFilter<2> dryden_across_wind(double speed, double sigma, double length, double step) {
  check_filter(speed, sigma, length, step);
  const double T = length / speed;
  const double K = sigma * std::sqrt(length / (std::numbers::pi * speed));
  // K (1 + sqrt(3) T s) / (1 + T s)^2 = (K/T^2 + sqrt(3) K/T s) / (s^2 + 2 s/T + 1/T^2),
  // in controllable canonical form.
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -1.0 / (T * T), -2.0 / T;
  const Eigen::Vector2d B(0.0, 1.0);
  const Eigen::RowVector2d C(K / (T * T), std::numbers::sqrt3 * K / T);
  return sampled<2>(A, B, C, step);
}

Wind::Wind(const WindSettings& settings, double step, std::uint64_t seed) : settings_(settings), seed_(seed) {
  if (!settings_.gusty()) {
    air_ = settings_.mean;
    return;
  }
  const Vector3 horizontal(settings_.mean.x(), settings_.mean.y(), 0.0);
  if (!(horizontal.norm() > 1e-9)) {
    throw std::invalid_argument(
        fmt::format("wind: gusts of {} m/s in a mean wind of ({}, {}, {}) m/s: expected a "
                    "mean wind with a horizontal part (the along-wind gust is along it)",
                    settings_.gust_intensity, settings_.mean.x(), settings_.mean.y(), settings_.mean.z()));
  }
  const double V = settings_.mean.norm();
  along_ = dryden_along_wind(V, settings_.gust_intensity, settings_.gust_length, step);
  across_ = dryden_across_wind(V, settings_.gust_intensity, settings_.gust_length, step);
  frame_.col(0) = horizontal.normalized();
  frame_.col(1) = kE3.cross(frame_.col(0));
  frame_.col(2) = kE3;
  // The draws of step 0 start each filter in its stationary distribution.
  const RandomStream stream(seed_, RandomSource::kWind);
  const std::array<double, 5> g = stream.normals<5>(0, 0);
  u_ = along_.stationary * Eigen::Matrix<double, 1, 1>(g[0]);
  v_ = across_.stationary * Eigen::Vector2d(g[1], g[2]);
  w_ = across_.stationary * Eigen::Vector2d(g[3], g[4]);
  update_air();
}

Vector3 Wind::gust_components() const {
  return Vector3((along_.output * u_)(0), (across_.output * v_)(0), (across_.output * w_)(0));
}

void Wind::advance() {
  ++k_;
  if (!settings_.gusty()) return;
  // The draws of step k carry each filter from t_{k-1} to t_k.
  const RandomStream stream(seed_, RandomSource::kWind);
  const std::array<double, 5> g = stream.normals<5>(k_, 0);
  u_ = along_.transition * u_ + along_.noise * Eigen::Matrix<double, 1, 1>(g[0]);
  v_ = across_.transition * v_ + across_.noise * Eigen::Vector2d(g[1], g[2]);
  w_ = across_.transition * w_ + across_.noise * Eigen::Vector2d(g[3], g[4]);
  update_air();
}

void Wind::update_air() { air_ = settings_.mean + frame_ * gust_components(); }

}  // namespace barsim
