// The [sensing] table of a scenario file and each [[world.vehicle]]'s
// `sensing` sub-table (docs/scenario.md, [sensing]): what each vehicle's
// sensor measures and how (core/control/sensing.hpp). No equation.
#pragma once

#include <array>

#include "core/control/sensing.hpp"
#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

/// [sensing] latency at most this many control periods (its samples are kept).
inline constexpr std::int64_t kMaxLatencySteps = 100'000;

/// Each vehicle's settings: [sensing] (defaults: exact) with the keys its
/// [[world.vehicle]] entry's `sensing` table gives instead. control_period
/// is h [s]: a rate must divide 1/h and a latency be a whole number of h.
/// Throws ScenarioError naming the key, its value and the nearest valid values.
std::array<SensingSettings, kVehicles> read_sensing(TomlTable& top, double control_period);

}  // namespace barsim
