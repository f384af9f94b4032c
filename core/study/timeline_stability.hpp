// The stability verdict of a scenario: the closed loop linearised at the
// equilibrium of every setpoint of its timeline (companion eq. 23), the
// theory's conditions with what to change when one fails, and one verdict
// line. `barsim analyze` prints it; `barsim sim` and `barsim run` refuse a
// file by it: all three reach the verdict through analyze_timeline.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/stability_report.hpp"
#include "core/scenario/scenario.hpp"
#include "core/study/condition_advice.hpp"

namespace barsim {

/// One setpoint of the timeline and the closed loop at its equilibrium.
struct SetpointStability {
  std::uint32_t sequence = 0;  ///< 1, 2, ... in time order
  double time = 0.0;           ///< [s]
  std::string label;
  /// At its equilibrium: by the invariance of companion eq. 28 (Remark 13)
  /// the same for every setpoint of equal pitch and normal force.
  EquilibriumStability equilibrium;
  bool stable() const { return equilibrium.hurwitz; }
  const ClosedLoopMode& slowest() const { return slowest_mode(equilibrium.modes); }
  double lowest_damping_ratio() const { return barsim::lowest_damping_ratio(equilibrium.modes); }
  /// "stable", "poorly damped" (stable, a mode's damping ratio below kPoorDampingRatio) or "unstable".
  std::string verdict() const;
};

struct TimelineStability {
  std::vector<SetpointStability> setpoints;  ///< every setpoint, or the one asked for
  std::size_t timeline_setpoints = 0;        ///< how many setpoints the timeline has
  /// At the paper's equilibrium (theta* = 0, F* = 0): the gains, the conditions, Theorem 29's blocks.
  StabilityReport report;
  std::vector<ConditionCheck> conditions;  ///< companion (88), (94), (100), signs, (49)-(50), tensions
  /// The controllers believe in another model than the world's
  /// ([control.believed]): the report is the design's, each setpoint's
  /// linearisation the true loop's at its own equilibrium.
  bool believed_differs = false;
  bool stable() const;
  std::vector<std::uint32_t> unstable_setpoints() const;
  double max_real_part() const;
  /// One line: "stable at all 4 setpoints", or "unstable at setpoint 4
  /// ("tilt"): eigenvalue +0.31 1/s" (and how many more).
  std::string verdict() const;
  /// A warning per poorly damped mode: its setpoint, damping ratio, period and motion.
  std::vector<std::string> warnings() const;
};

/// The verdict over the setpoints of the timeline, or only over setpoint
/// `only` (1-based; UsageError-free: the caller checks the range).
TimelineStability analyze_timeline(const Scenario& scenario, std::optional<std::uint32_t> only = std::nullopt);

/// An eigenvalue as the verdicts print it: "+0.31 1/s", "-0.2 +- 3.1i 1/s".
std::string eigenvalue_text(std::complex<double> eigenvalue);

}  // namespace barsim
