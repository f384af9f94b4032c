#include "runtime/protocol/event_ledger.hpp"

#include <fmt/format.h>

namespace barsim::dds {

std::optional<std::string> EventLedger::number_problem(std::uint32_t sequence) const {
  if (sequence == 0 || sequence > held_.size()) {
    return fmt::format("{} number {} is not in this run (expected 1 to {})", kind_, sequence, held_.size());
  }
  if (held_[sequence - 1]) return fmt::format("{} number {} was already received", kind_, sequence);
  return std::nullopt;
}

std::optional<std::string> EventLedger::admit(std::uint32_t sequence) {
  if (auto problem = number_problem(sequence)) return problem;
  held_[sequence - 1] = true;
  refused_.erase(sequence);
  return std::nullopt;
}

void EventLedger::refused(std::uint32_t sequence, const std::string& why) {
  if (sequence == 0 || sequence > held_.size() || held_[sequence - 1]) return;
  refused_[sequence] = why;
}

std::optional<std::uint32_t> EventLedger::first_missing(std::uint32_t issued) const {
  for (std::uint32_t s = 1; s <= issued; ++s) {
    if (s > held_.size() || !held_[s - 1]) return s;
  }
  return std::nullopt;
}

bool EventLedger::holds_first(std::uint32_t issued) const { return !first_missing(issued).has_value(); }

std::optional<std::string> EventLedger::blocking_refusal(std::uint32_t issued) const {
  const std::optional<std::uint32_t> missing = first_missing(issued);
  if (!missing) return std::nullopt;
  const auto it = refused_.find(*missing);
  if (it == refused_.end()) return std::nullopt;
  return fmt::format("{} {} was refused: {}", kind_, *missing, it->second);
}

std::optional<std::string> NeededRefusal::check(const std::optional<std::string>& refusal) {
  if (!refusal) {
    since_.reset();
    return std::nullopt;
  }
  const auto now = std::chrono::steady_clock::now();
  if (!since_) since_ = now;
  if (now - *since_ < kGrace) return std::nullopt;
  return refusal;
}

}  // namespace barsim::dds
