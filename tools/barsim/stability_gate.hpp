// `sim` and `run` refuse gains whose linearised closed loop is not Hurwitz at
// the equilibrium of some setpoint of the timeline, unless the user
// explicitly allows an unstable run: the verdict `barsim analyze` prints,
// reached through the same analyze_timeline.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "core/scenario/scenario.hpp"
#include "core/study/timeline_stability.hpp"

namespace barsim::cli {

/// What the gate found.
struct StabilityVerdict {
  TimelineStability timeline;
  /// Some equilibrium the run visits is not Hurwitz (so the run was allowed to be unstable).
  bool unstable() const { return !timeline.stable(); }
  /// The summary's `unstable_allowed` and `analysis` keys.
  void add_to_summary(nlohmann::json& summary) const;
};

/// The analysis of the scenario, or std::nullopt after printing why the
/// command refuses to run it.
std::optional<StabilityVerdict> stability_gate(const Scenario& scenario, bool allow_unstable,
                                               const std::string& command);

}  // namespace barsim::cli
