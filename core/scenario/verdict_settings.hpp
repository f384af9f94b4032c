// The [verdict] table of a scenario file: the bands and the window that
// decide whether a phase settled and whether the run converged
// (docs/analysis.md, "Settled and converged"). SI inside: angles in rad.
#pragma once

#include "core/model/units.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

struct VerdictSettings {
  double position_band = 0.02;                         ///< |p - p*| [m]
  double angle_band = 2.0 * kRadiansPerDegree;         ///< |yaw - yaw*| and |pitch - pitch*| [rad]
  double speed_band = 0.05;                            ///< |v| [m/s]
  double angular_rate_band = 5.0 * kRadiansPerDegree;  ///< |w| [rad/s]
  double window = 3.0;                                 ///< [s]
};

/// The window holds at most this many control periods: the summary keeps
/// the samples of the run's last window, so its memory is bounded by this.
inline constexpr double kMaxWindowSteps = 1e6;

/// The [verdict] table (defaults when it is absent); throws ScenarioError
/// naming the key, its value and what was expected.
VerdictSettings read_verdict(TomlTable& top, double control_period);

}  // namespace barsim
