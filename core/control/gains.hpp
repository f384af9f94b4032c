// Controller gains: the base gains a user chooses and the per-vehicle gains
// each vehicle's law (paper eq. 12, companion eq. 48) uses.
#pragma once

#include <array>

namespace barsim {

/// Base gains of the design relations (companion eqs. 85, 92a, 98).
struct BaseGains {
  double kp_x = 0.0;  ///< [1/s^2]
  double kd_x = 0.0;  ///< [1/s]
  double kp_y = 0.0;  ///< [1/s^2]
  double kd_y = 0.0;  ///< [1/s]
  double kp_z = 0.0;  ///< [1/s^2]
  double kd_z = 0.0;  ///< [1/s]
  double ki_z = 0.0;  ///< [1/s^3]
  double k_r = 0.0;   ///< attitude inner-loop gain [1/s]
};

/// Gains of one vehicle's law. kp_psi, kd_psi are the yaw gains as companion
/// eq. 92a defines them (the law uses them with the sign of ERRATA 5).
struct VehicleGains {
  double kp_x = 0.0;    ///< [1/s^2]
  double kd_x = 0.0;    ///< [1/s]
  double kp_y = 0.0;    ///< [1/s^2]
  double kd_y = 0.0;    ///< [1/s]
  double kp_psi = 0.0;  ///< [1/s^2]
  double kd_psi = 0.0;  ///< [1/s]
  double kp_z = 0.0;    ///< [1/s^2]
  double kd_z = 0.0;    ///< [1/s]
  double ki_z = 0.0;    ///< [1/s^3]
  double k_r = 0.0;     ///< [1/s]
};

using VehicleGainsPair = std::array<VehicleGains, 2>;

}  // namespace barsim
