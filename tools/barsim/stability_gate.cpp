#include "tools/barsim/stability_gate.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "tools/barsim/analysis_json.hpp"

namespace barsim::cli {

void StabilityVerdict::add_to_summary(nlohmann::json& summary) const {
  summary["unstable_allowed"] = unstable();
  summary["analysis"] = timeline_json(timeline);
}

std::optional<StabilityVerdict> stability_gate(const Scenario& s, bool allow_unstable, const std::string& command) {
  StabilityVerdict verdict{analyze_timeline(s)};
  if (verdict.unstable() && !allow_unstable) {
    fmt::print(stderr,
               "barsim {}: refusing to run {}: the linearised closed loop is not Hurwitz: {}; see `barsim analyze "
               "{}`, or pass --allow-unstable to run it anyway\n",
               command, s.source, verdict.timeline.verdict(), s.source);
    return std::nullopt;
  }
  return verdict;
}

}  // namespace barsim::cli
