#include "runtime/protocol/cable_check.hpp"

#include <fmt/format.h>

#include <cmath>

namespace barsim::dds {

std::optional<std::string> cable_problem(const CableStep& cables) {
  if (cables.event_count < 0 || cables.event_count > kMaxCableEvents) {
    return fmt::format("cable event count {} (expected 0 to {})", cables.event_count, kMaxCableEvents);
  }
  for (const double impulse : cables.impulse) {
    if (!std::isfinite(impulse)) return "non-finite cable impulses (expected finite numbers)";
  }
  for (int k = 0; k < cables.event_count; ++k) {
    const CableEvent& e = cables.events[static_cast<std::size_t>(k)];
    if (e.cable < 0 || e.cable >= kVehicles) {
      return fmt::format("cable event {} is of cable index {} (expected 0 to {})", k + 1, e.cable, kVehicles - 1);
    }
    if (e.kind != CableEventKind::kSlack && e.kind != CableEventKind::kSnap) {
      return fmt::format("cable event {} is of kind {} (expected {}, slack, or {}, snap)", k + 1,
                         static_cast<int>(e.kind), static_cast<int>(CableEventKind::kSlack),
                         static_cast<int>(CableEventKind::kSnap));
    }
    if (!std::isfinite(e.t) || !std::isfinite(e.impulse) || !std::isfinite(e.energy_lost)) {
      return fmt::format("cable event {} has non-finite values (expected finite numbers)", k + 1);
    }
  }
  return std::nullopt;
}

}  // namespace barsim::dds
