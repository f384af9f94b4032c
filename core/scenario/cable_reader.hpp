// The [cables] table of a scenario file: what the plant does when a cable's
// tension would turn negative (core/sim/cable_events.hpp), and the check that
// a cable slack at the start ([initial] cable_extent < 1) has a model that
// lets it be slack (docs/scenario.md, [cables]).
#pragma once

#include <array>
#include <optional>

#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"
#include "core/sim/cable_events.hpp"

namespace barsim {

/// [cables] event_tolerance at most this [s]: a tenth of the shortest
/// control period, 1e-5 s.
inline constexpr double kMaxEventTolerance = 1e-6;

struct CablesTable {
  CableSettings settings;
  /// Line of `model = "rigid"` when the file says so (for messages that name it).
  std::optional<int> rigid_line;
};

/// The [cables] table (defaults when it is absent); throws ScenarioError
/// naming the key, its value and what was expected.
CablesTable read_cables(TomlTable& top);

/// [initial] cable_extent: the distance from each attachment point to its
/// vehicle as a fraction of the cable length, each in (0, 1] (default 1, taut).
/// An extent below 1 is a cable slack at the start, refused with a rigid model.
std::array<double, kVehicles> read_cable_extent(TomlTable& initial, const CablesTable& cables);

}  // namespace barsim
