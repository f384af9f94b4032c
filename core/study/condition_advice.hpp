// What to change when a condition of the theory fails: the scenario keys a
// condition depends on, the bound, and which way to move each key, read off
// the condition itself (its left side is a base gain) and, for the keys on
// its right side, off the sign of the margin's derivative.
#pragma once

#include <string>
#include <vector>

#include "core/analysis/stability_report.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim {

/// A condition of the theory as analyze checks it: the scenario keys it
/// depends on and, when it fails, a sentence saying which way to move them.
struct ConditionCheck {
  Condition condition;
  std::string keys;    ///< e.g. "k_r, kp_x, kd_x"
  std::string advice;  ///< empty when the condition holds
};

/// Every condition of the report (companion (88), (94), (100), (57),
/// Remark 24, (49)-(50)) with its keys and, when it fails, its advice.
std::vector<ConditionCheck> check_conditions(const Scenario& scenario, const StabilityReport& report);

}  // namespace barsim
