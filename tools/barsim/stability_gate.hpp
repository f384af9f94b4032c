// `sim` and `run` refuse gains whose linearised closed loop is not Hurwitz,
// at the paper's equilibrium or at that of any setpoint with a pitch or a
// normal force, unless the user explicitly allows an unstable run.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/stability_report.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim::cli {

/// What the gate found.
struct StabilityVerdict {
  StabilityReport report;                         ///< at the paper's equilibrium (theta* = 0, F* = 0)
  std::vector<std::uint32_t> unstable_setpoints;  ///< setpoints whose own equilibrium is not Hurwitz
  /// Some equilibrium the run visits is not Hurwitz (so the run was allowed to be unstable).
  bool unstable() const { return !report.hurwitz || !unstable_setpoints.empty(); }
  /// The summary's `unstable_allowed` and `analysis` keys.
  void add_to_summary(nlohmann::json& summary) const;
};

/// The analysis of the scenario, or std::nullopt after printing why the
/// command refuses to run it.
std::optional<StabilityVerdict> stability_gate(const Scenario& scenario, bool allow_unstable,
                                               const std::string& command);

}  // namespace barsim::cli
