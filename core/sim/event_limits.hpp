// The one set of limits on a run's events. The scenario parser refuses an
// event outside them (file:line:key), and the agents and the plant refuse the
// same event when it comes over the wire, with the same words: a scenario
// that parses is one whose events every process accepts.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "core/sim/timeline.hpp"

namespace barsim {

/// A setpoint's position may be at most this far from the origin [m].
inline constexpr double kMaxSetpointDistance = 1000.0;
/// |pitch| of a setpoint at most this [deg]: the law needs a bar that is not vertical.
inline constexpr double kMaxSetpointPitchDeg = 85.0;
/// |force| of a disturbance, and |normal force| of a setpoint, at most this
/// [N]: far beyond any load a UAV carries; the bound only refuses numbers
/// that cannot be meant.
inline constexpr double kMaxDisturbanceForce = 1e5;
/// A disturbance acts at most this far from the bar's centre [m].
inline constexpr double kMaxBarOffset = 1000.0;
/// A run has at most this many setpoints, and this many disturbances, at
/// any instants (all at one, if it likes): every process holds them all,
/// and every one applied is reported to the recorder.
inline constexpr std::size_t kMaxEventsOfAKind = 10000;

/// What is wrong with an event: the field (as the scenario names it), what
/// it is, and what was expected.
struct EventProblem {
  std::string key;       ///< "time", "position", "pitch_deg", "normal_force", "duration", "force", "bar_offset"
  std::string what;      ///< "position 1500 m from the origin"
  std::string expected;  ///< "within 1000 m"
  /// "position 1500 m from the origin (expected within 1000 m)": the words on the wire.
  std::string message() const { return what + " (expected " + expected + ")"; }
};

/// Why a setpoint cannot be in a run that ends at run_end [s], if it cannot.
std::optional<EventProblem> setpoint_problem(const SetpointEvent& e, double run_end);
/// Why a disturbance cannot be in a run that ends at run_end [s], if it cannot.
std::optional<EventProblem> disturbance_problem(const DisturbanceEvent& e, double run_end);

/// The first field in which an event received differs from the scenario's
/// event with the same number, as "position (900, 0, 0.5) instead of (0.5, 0, 0.4)".
std::optional<std::string> difference(const SetpointEvent& received, const SetpointEvent& expected);
std::optional<std::string> difference(const DisturbanceEvent& received, const DisturbanceEvent& expected);

}  // namespace barsim
