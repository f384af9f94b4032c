// Angle units: SI (radians) inside barsim, degrees in scenarios, CSV and
// summaries (docs/scenario.md).
#pragma once

#include <numbers>

namespace barsim {

inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
inline constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

}  // namespace barsim
