#include "runtime/event_ledger.hpp"

#include <fmt/format.h>

namespace barsim::dds {

std::optional<std::string> EventLedger::admit(std::uint32_t sequence) {
  if (sequence == 0 || sequence > held_.size()) {
    return fmt::format("{} number {} is not in this run (expected 1 to {})", kind_, sequence, held_.size());
  }
  if (held_[sequence - 1]) return fmt::format("{} number {} was already received", kind_, sequence);
  held_[sequence - 1] = true;
  return std::nullopt;
}

std::optional<std::uint32_t> EventLedger::first_missing(std::uint32_t issued) const {
  for (std::uint32_t s = 1; s <= issued; ++s) {
    if (s > held_.size() || !held_[s - 1]) return s;
  }
  return std::nullopt;
}

bool EventLedger::holds_first(std::uint32_t issued) const { return !first_missing(issued).has_value(); }

}  // namespace barsim::dds
