// What a reader of the plant's states refuses of their cable fields
// (SystemState.taut, impulse, cable_events, cable_event_count): the wire
// is not trusted to keep within barsim's ranges (docs/reliability.md).
#pragma once

#include <optional>
#include <string>

#include "core/sim/cable_events.hpp"

namespace barsim::dds {

/// Why a state's cables cannot be a plant's, or nullopt: an event count
/// outside 0 to kMaxCableEvents, an event of a cable index other than 0 and
/// 1 or of an unknown kind, or a non-finite impulse, time or energy. Only the
/// first event_count events are read.
std::optional<std::string> cable_problem(const CableStep& cables);

}  // namespace barsim::dds
