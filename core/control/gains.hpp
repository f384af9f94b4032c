// Controller gains: the base gains a user chooses and the per-vehicle gains
// each vehicle's law (paper eq. 12, companion eq. 48) uses. Each set is
// listed once, as X(name, unit, positive); the structs, the key tables (the
// scenario's keys, the analysis output) and the wire description
// (runtime/transport/message_fields.hpp) are all made from these lists.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "core/model/parameters.hpp"

namespace barsim {

/// The base gains of the design relations (companion eqs. 85, 92a, 98).
// clang-format off
#define BARSIM_BASE_GAINS(X) \
  X(kp_x, "1/s^2", false)    \
  X(kd_x, "1/s",   false)    \
  X(kp_y, "1/s^2", false)    \
  X(kd_y, "1/s",   false)    \
  X(kp_z, "1/s^2", false)    \
  X(kd_z, "1/s",   false)    \
  X(ki_z, "1/s^3", false)    \
  X(k_r,  "1/s",   true)
// clang-format on

/// The gains of one vehicle's law. kp_psi, kd_psi are the yaw gains as
/// companion eq. 92a defines them (the law uses them with the sign of
/// errata E5); k_r is the attitude inner-loop gain.
// clang-format off
#define BARSIM_VEHICLE_GAINS(X) \
  X(kp_x,   "1/s^2", false)     \
  X(kd_x,   "1/s",   false)     \
  X(kp_y,   "1/s^2", false)     \
  X(kd_y,   "1/s",   false)     \
  X(kp_psi, "1/s^2", false)     \
  X(kd_psi, "1/s",   false)     \
  X(kp_z,   "1/s^2", false)     \
  X(kd_z,   "1/s",   false)     \
  X(ki_z,   "1/s^3", false)     \
  X(k_r,    "1/s",   true)
// clang-format on

#define BARSIM_GAIN_MEMBER(name, unit, positive) double name = 0.0;

struct BaseGains {
  BARSIM_BASE_GAINS(BARSIM_GAIN_MEMBER)
};

struct VehicleGains {
  BARSIM_VEHICLE_GAINS(BARSIM_GAIN_MEMBER)
};

#undef BARSIM_GAIN_MEMBER

using VehicleGainsPair = std::array<VehicleGains, kVehicles>;

/// The attitude gain of a fully-actuated vehicle: an ideal attitude loop
/// (k_r -> infinity), whose applied force is the desired force u_j itself
/// (companion Sections VI-E and VI-F assume it). Every 1/k_r term of the
/// design relations (85a), (92a) vanishes with it.
inline constexpr double kIdealAttitudeGain = std::numeric_limits<double>::infinity();

/// Whether the vehicle is fully actuated (its k_r is kIdealAttitudeGain).
inline bool fully_actuated(const VehicleGains& k) { return std::isinf(k.k_r); }

/// One gain: its scenario key, its unit, where it is, and whether it must be > 0.
template <typename Gains>
struct GainKey {
  std::string_view key;
  std::string_view unit;
  double Gains::*member;
  bool positive;
};

#define BARSIM_BASE_GAIN_KEY(name, unit, positive) GainKey<BaseGains>{#name, unit, &BaseGains::name, positive},
#define BARSIM_VEHICLE_GAIN_KEY(name, unit, positive) GainKey<VehicleGains>{#name, unit, &VehicleGains::name, positive},

/// Every base gain, in the order of BARSIM_BASE_GAINS.
inline constexpr std::array kBaseGainKeys{BARSIM_BASE_GAINS(BARSIM_BASE_GAIN_KEY)};
/// Every per-vehicle gain, in the order of BARSIM_VEHICLE_GAINS.
inline constexpr std::array kVehicleGainKeys{BARSIM_VEHICLE_GAINS(BARSIM_VEHICLE_GAIN_KEY)};

#undef BARSIM_BASE_GAIN_KEY
#undef BARSIM_VEHICLE_GAIN_KEY

}  // namespace barsim
