#include "tools/barsim/stability_gate.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "core/model/units.hpp"

namespace barsim::cli {

void StabilityVerdict::add_to_summary(nlohmann::json& summary) const {
  summary["unstable_allowed"] = unstable();
  summary["analysis"] = {
      {"hurwitz", report.hurwitz}, {"max_real_part", report.max_real_part}, {"unstable_setpoints", unstable_setpoints}};
}

std::optional<StabilityVerdict> stability_gate(const Scenario& s, bool allow_unstable, const std::string& command) {
  StabilityVerdict verdict{analyze_stability(s.model, s.control.vehicles, s.analysis_lambda), {}};
  const StabilityReport& stability = verdict.report;
  if (!stability.hurwitz && !allow_unstable) {
    fmt::print(stderr,
               "barsim {}: refusing to run {}: the linearised closed loop is not Hurwitz (largest real part {}); "
               "see `barsim analyze {}`, or pass --allow-unstable to run it anyway\n",
               command, s.source, stability.max_real_part, s.source);
    return std::nullopt;
  }
  // A setpoint with a pitch or a normal force has an equilibrium of its own.
  for (const SetpointEvent& e : s.setpoints) {
    if (e.setpoint.pitch == 0.0 && e.setpoint.normal_force == 0.0) continue;
    const EquilibriumStability at =
        analyze_equilibrium(s.model, s.control.vehicles, e.setpoint, s.analysis_lambda, false);
    if (at.hurwitz) continue;
    verdict.unstable_setpoints.push_back(e.sequence);
    if (allow_unstable) continue;
    fmt::print(stderr,
               "barsim {}: refusing to run {}: at the equilibrium of setpoint {} (pitch {} deg, normal force {} N) "
               "the linearised closed loop is not Hurwitz (largest real part {}); see `barsim analyze {} --setpoint "
               "{}`, or pass --allow-unstable to run it anyway\n",
               command, s.source, e.sequence, e.setpoint.pitch * kDegreesPerRadian, e.setpoint.normal_force,
               at.max_real_part, s.source, e.sequence);
    return std::nullopt;
  }
  return verdict;
}

}  // namespace barsim::cli
