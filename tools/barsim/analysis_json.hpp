// The JSON form of `barsim analyze --json` (keys documented in docs/analysis.md).
#pragma once

#include <nlohmann/json.hpp>

#include "core/analysis/stability_report.hpp"

namespace barsim::cli {

nlohmann::json eigenvalues_json(const EigenvalueList& values);
nlohmann::json gains_json(const VehicleGains& gains);
nlohmann::json analysis_json(const StabilityReport& report);
/// What distinguishes one pairing of vehicles and cables from another.
nlohmann::json pairing_json(const StabilityReport& report);

}  // namespace barsim::cli
