// The saturation function of companion eq. 47 and the input bound of
// eqs. 49-50.
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "core/control/gains.hpp"

namespace barsim {

inline constexpr double kNoSaturation = std::numeric_limits<double>::infinity();

/// Saturation constants sigma of companion eq. 48, per channel. Infinity
/// (the default) turns a channel's saturation off, so the law degenerates into
/// the unsaturated law of eq. 43 (paper eq. 12).
struct SaturationLimits {
  double position_x = kNoSaturation;  ///< sigma_p,x [m]
  double velocity_x = kNoSaturation;  ///< sigma_d,x [m/s]
  double position_y = kNoSaturation;  ///< sigma_p,y [m]
  double velocity_y = kNoSaturation;  ///< sigma_d,y [m/s]
  double position_z = kNoSaturation;  ///< sigma_p,z [m]
  double velocity_z = kNoSaturation;  ///< sigma_d,z [m/s]
  double yaw_rate = kNoSaturation;    ///< sigma_d,psi [rad/s]
  double integral = kNoSaturation;    ///< sigma_i,z [m/s^2], bounds ki_z xi
  bool all_finite() const;
};

/// Saturation channel bits reported in a command's flags (a channel counts
/// as saturated when its argument exceeds its sigma).
enum SaturationChannel : unsigned {
  kSatPositionX = 1u << 0, kSatVelocityX = 1u << 1, kSatPositionY = 1u << 2, kSatVelocityY = 1u << 3,
  kSatPositionZ = 1u << 4, kSatVelocityZ = 1u << 5, kSatYawRate = 1u << 6, kSatIntegral = 1u << 7,
};

/// sat_sigma(x) = sigma x / sqrt(sigma^2 + x^2) (companion eq. 47's example):
/// odd, sat(0) = 0, 0 < sat' <= 1, sat'(0) = 1, holomorphic.
template <typename S> S saturate(double sigma, const S& x) {
  using std::sqrt;
  if (std::isinf(sigma)) return x;
  return S(sigma) * x / sqrt(S(sigma * sigma) + x * x);
}

/// sat_sigma^-1(y) for |y| < sigma.
double saturate_inverse(double sigma, double y);

/// sat_sigma'(x) = sigma^3 / (sigma^2 + x^2)^(3/2).
double saturation_slope(double sigma, double x);

/// Bound on |u_j - u_hat_j| of the saturated law (companion eqs. 49-50). The
/// printed eq. 49 sums the yaw and integral terms in quadrature with the
/// lateral and vertical terms they are added to, which does not bound their
/// sum; this is the triangle-inequality bound per axis. Infinite when any
/// channel is unsaturated.
double input_bound(double vehicle_mass, double attachment, const VehicleGains& gains, const SaturationLimits& limits);

}  // namespace barsim
