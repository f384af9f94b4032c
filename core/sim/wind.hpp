// The air's velocity: a mean wind plus Dryden turbulence (MIL-F-8785C),
// each gust component the output of its shaping filter driven by white
// noise, discretised exactly for the control step and held over each step
// (docs/model.md, "Drag and wind"). With V = |mean|, isotropic sigma and L:
//   along-wind (horizontal, along the mean wind):
//     H_u(s) = sigma sqrt(2L/(pi V)) / (1 + (L/V) s)
//   crosswind (horizontal) and vertical:
//     H_v(s) = sigma sqrt(L/(pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2
// driven by noise of unit one-sided spectral density (so that each
// component's variance is sigma^2). The gust starts in its stationary
// distribution and is a pure function of the seed (RandomSource::kWind).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/model/linalg.hpp"

namespace barsim {

/// The default Dryden scale L [m]: MIL-F-8785C's low-altitude horizontal
/// scale L_u = h / (0.177 + 0.000823 h)^1.2 (h, L in ft) at about 7 m above
/// the ground, where a bar carried by two small UAVs flies.
inline constexpr double kDefaultGustLength = 50.0;

struct WindSettings {
  Vector3 mean = Vector3::Zero();           ///< the mean wind's velocity [m/s], world frame
  double gust_intensity = 0.0;              ///< sigma [m/s], each component's standard deviation; 0: no gusts
  double gust_length = kDefaultGustLength;  ///< L [m], the Dryden scale length
  bool configured() const { return gusty() || mean != Vector3::Zero(); }
  bool gusty() const { return gust_intensity > 0.0; }
};

/// A linear shaping filter x' = A x + B eta, y = C x (eta of unit one-sided
/// spectral density: two-sided intensity pi), sampled exactly at the step h:
/// x_{k+1} = Phi x_k + F e_k with e_k standard normal, Phi = exp(A h) and
/// F F' = Q_d, the covariance of the noise over a step (Van Loan's method).
/// x_0 = S e_0 with S S' = P, the stationary covariance.
template <int N>
struct SampledFilter {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Row = Eigen::Matrix<double, 1, N>;
  Matrix transition;  ///< Phi
  Matrix noise;       ///< F
  Matrix stationary;  ///< S
  Row output;         ///< C
};

/// The Dryden filters for V = speed [m/s], sigma [m/s], L [m] at the step h [s].
SampledFilter<1> dryden_along_wind(double speed, double sigma, double length, double step);
SampledFilter<2> dryden_across_wind(double speed, double sigma, double length, double step);

/// The air's velocity step by step: w_air,k = mean + gust(t_k), held over
/// [t_k, t_k+1]. The gust's frame: e_u the mean wind's horizontal direction,
/// e_v = e3 x e_u, e3.
class Wind {
 public:
  /// Throws std::invalid_argument for gusts without a mean wind with a
  /// horizontal part, or a length or step that is not > 0.
  Wind(const WindSettings& settings, double step, std::uint64_t seed);

  /// The air's velocity over the current step [m/s].
  const Vector3& air_velocity() const { return air_; }
  /// The gust of the current step, (u, v, w) in the gust's frame [m/s].
  Vector3 gust_components() const;
  /// To the next step: the gust filters advance by one step with its draws.
  void advance();

 private:
  void update_air();

  WindSettings settings_;
  std::uint64_t seed_;
  std::int64_t k_ = 0;
  Eigen::Matrix3d frame_ = Eigen::Matrix3d::Identity();  ///< columns e_u, e_v, e3
  SampledFilter<1> along_{};
  SampledFilter<2> across_{};
  Eigen::Matrix<double, 1, 1> u_ = Eigen::Matrix<double, 1, 1>::Zero();
  Eigen::Vector2d v_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d w_ = Eigen::Vector2d::Zero();
  Vector3 air_ = Vector3::Zero();
};

}  // namespace barsim
