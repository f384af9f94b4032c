// `sim` and `run` refuse gains whose linearised closed loop is not Hurwitz,
// at the paper's equilibrium or at that of any setpoint with a pitch or a
// normal force, unless the user explicitly allows an unstable run.
#pragma once

#include <string>

#include "core/analysis/stability_report.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim::cli {

/// The analysis of the scenario, or std::nullopt after printing why the
/// command refuses to run it.
std::optional<StabilityReport> stability_gate(const Scenario& scenario, bool allow_unstable,
                                              const std::string& command);

}  // namespace barsim::cli
