// The JSON form of `barsim analyze --json` (keys documented in docs/analysis.md).
#pragma once

#include <nlohmann/json.hpp>

#include "core/analysis/stability_report.hpp"
#include "core/study/timeline_stability.hpp"

namespace barsim::cli {

nlohmann::json eigenvalues_json(const EigenvalueList& values);
nlohmann::json gains_json(const VehicleGains& gains);
nlohmann::json analysis_json(const StabilityReport& report);
/// What distinguishes one pairing of vehicles and cables from another.
nlohmann::json pairing_json(const StabilityReport& report);
/// The conditions with the keys they depend on and, when one fails, its advice.
nlohmann::json conditions_json(const std::vector<ConditionCheck>& conditions);
/// One row per setpoint and the verdict: `barsim analyze --json`'s `timeline`, summary.json's `analysis`.
nlohmann::json timeline_json(const TimelineStability& timeline);

}  // namespace barsim::cli
