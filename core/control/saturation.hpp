// The saturation function of companion eq. 47 and the input bound of
// eqs. 49-50.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "core/control/gains.hpp"

namespace barsim {

inline constexpr double kNoSaturation = std::numeric_limits<double>::infinity();

/// The saturation channels of companion eq. 48, once, as X(name, unit,
/// symbol): the order of a command's saturation bits (bit k is the k-th
/// channel), of the scenario's [control.saturation] keys and of the wire's
/// VehicleDescription.saturation.
// clang-format off
#define BARSIM_SATURATION_CHANNELS(X)    \
  X(position_x, "m",     "sigma_p,x")    \
  X(velocity_x, "m/s",   "sigma_d,x")    \
  X(position_y, "m",     "sigma_p,y")    \
  X(velocity_y, "m/s",   "sigma_d,y")    \
  X(position_z, "m",     "sigma_p,z")    \
  X(velocity_z, "m/s",   "sigma_d,z")    \
  X(yaw_rate,   "rad/s", "sigma_d,psi")  \
  X(integral,   "m/s^2", "sigma_i,z")
// clang-format on

/// Saturation constants sigma of companion eq. 48, per channel (integral
/// bounds ki_z xi). Infinity (the default) turns a channel's saturation off,
/// so the law degenerates into the unsaturated law of eq. 43 (paper eq. 12).
struct SaturationLimits {
#define BARSIM_SATURATION_MEMBER(name, unit, symbol) double name = kNoSaturation;
  BARSIM_SATURATION_CHANNELS(BARSIM_SATURATION_MEMBER)
#undef BARSIM_SATURATION_MEMBER
  bool all_finite() const;
};

/// One saturation channel: its scenario key, unit, symbol and member.
struct SaturationChannel {
  std::string_view key;
  std::string_view unit;
  std::string_view symbol;
  double SaturationLimits::*member;
};

#define BARSIM_SATURATION_KEY(name, unit, symbol) SaturationChannel{#name, unit, symbol, &SaturationLimits::name},
/// Every channel in bit order: a command's `saturated` has bit k set when channel k saturated.
inline constexpr std::array kSaturationChannels{BARSIM_SATURATION_CHANNELS(BARSIM_SATURATION_KEY)};
#undef BARSIM_SATURATION_KEY

/// The bit of a channel in a command's `saturated`, e.g. saturation_bit(&SaturationLimits::integral).
constexpr unsigned saturation_bit(double SaturationLimits::*channel) {
  for (size_t b = 0; b < kSaturationChannels.size(); ++b) {
    if (kSaturationChannels[b].member == channel) return 1u << b;
  }
  return 0;
}

/// sat_sigma(x) = sigma x / sqrt(sigma^2 + x^2) (companion eq. 47's example):
/// odd, sat(0) = 0, 0 < sat' <= 1, sat'(0) = 1, holomorphic.
template <typename S>
S saturate(double sigma, const S& x) {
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
