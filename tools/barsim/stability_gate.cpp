#include "tools/barsim/stability_gate.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace barsim::cli {

std::optional<StabilityReport> stability_gate(const Scenario& s, bool allow_unstable, const std::string& command) {
  StabilityReport stability = analyze_stability(s.model, s.control.vehicles, s.analysis_lambda);
  if (!stability.hurwitz && !allow_unstable) {
    fmt::print(stderr,
               "barsim {}: refusing to run {}: the linearised closed loop is not Hurwitz (largest real part {}); "
               "see `barsim analyze {}`, or pass --allow-unstable to run it anyway\n",
               command, s.source, stability.max_real_part, s.source);
    return std::nullopt;
  }
  return stability;
}

}  // namespace barsim::cli
