// The saturation of companion eq. 47, its inverse and slope, and the bound on
// |u_j - u_hat_j| of companion eqs. 49-50 (per axis by the triangle inequality:
// docs/model.md).

#include "core/control/saturation.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace barsim {

bool SaturationLimits::all_finite() const {
  for (const SaturationChannel& c : kSaturationChannels) {
    if (!std::isfinite(this->*c.member)) return false;
  }
  return true;
}

double saturate_inverse(double sigma, double y) {
  if (std::isinf(sigma)) return y;
  if (!(std::abs(y) < sigma)) {
    throw std::domain_error(
        fmt::format("saturation inverse of {} with sigma = {}: expected |value| < sigma", y, sigma));
  }
  return sigma * y / std::sqrt(sigma * sigma - y * y);
}

double saturation_slope(double sigma, double x) {
  if (std::isinf(sigma)) return 1.0;
  const double s2 = sigma * sigma;
  return s2 * sigma / std::pow(s2 + x * x, 1.5);
}

double input_bound(double vehicle_mass, double attachment, const VehicleGains& k, const SaturationLimits& s) {
  if (!s.all_finite()) return kNoSaturation;
  const double x = std::abs(k.kp_x) * s.position_x + std::abs(k.kd_x) * s.velocity_x;
  const double y = std::abs(k.kp_y) * s.position_y + std::abs(k.kd_y) * s.velocity_y +
                   std::abs(attachment) * (std::abs(k.kp_psi) + std::abs(k.kd_psi) * s.yaw_rate);
  const double z = std::abs(k.kp_z) * s.position_z + std::abs(k.kd_z) * s.velocity_z + s.integral;
  return vehicle_mass * std::sqrt(x * x + y * y + z * z);
}

}  // namespace barsim
