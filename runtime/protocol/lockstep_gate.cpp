#include "runtime/protocol/lockstep_gate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vector>

namespace barsim::dds {

LockstepGate::LockstepGate(const EventLedger& disturbances, std::int64_t window)
    : disturbances_(&disturbances), window_(window) {}

bool LockstepGate::answered(std::int64_t k, const Answers& answers) {
  for (const std::optional<std::int64_t>& a : answers) {
    if (!a || *a != k) return false;
  }
  return true;
}

bool LockstepGate::covered(std::int64_t k) const {
  return grant_ && grant_->horizon_step >= k && disturbances_->holds_first(grant_->disturbances_issued);
}

bool LockstepGate::recording_allows(std::int64_t k) const { return !recording_ || k - recorded_ < window_; }

std::string LockstepGate::stall_reason(std::int64_t k, const Answers& answers, double bound) const {
  if (k >= 0 && !answered(k, answers)) {
    std::vector<std::string> late;
    for (size_t j = 0; j < answers.size(); ++j) {
      if (answers[j] == k) continue;
      late.push_back(answers[j] ? fmt::format("vehicle {} (last answered step {})", j + 1, *answers[j])
                                : fmt::format("vehicle {} (no command yet)", j + 1));
    }
    return fmt::format("no command for step {} from {} within {} s", k, fmt::join(late, ", "), bound);
  }
  if (!grant_) return fmt::format("no time grant from the supervisor within {} s", bound);
  if (grant_->horizon_step < k + 1) {
    return fmt::format("no time grant covering step {} within {} s (granted up to step {})", k + 1, bound,
                       grant_->horizon_step);
  }
  if (const auto refused = disturbances_->blocking_refusal(grant_->disturbances_issued)) {
    return fmt::format("{}; the run cannot go on without it (step {} waits for it)", *refused, k + 1);
  }
  if (!disturbances_->holds_first(grant_->disturbances_issued)) {
    return fmt::format("disturbance {} not received within {} s (granted with {} issued)",
                       *disturbances_->first_missing(grant_->disturbances_issued), bound, grant_->disturbances_issued);
  }
  return fmt::format("the recorder confirmed no row after {} within {} s (step {} waits for it)", recorded_ - 1, bound,
                     k + 1);
}

}  // namespace barsim::dds
