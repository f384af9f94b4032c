// The [timeline] table of a scenario file (docs/scenario.md, [timeline]):
// its setpoints and disturbances, each checked against the limits of a run
// (core/sim/event_limits.hpp) and numbered in time order.
#pragma once

#include <vector>

#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"
#include "core/sim/timeline.hpp"

namespace barsim {

/// The setpoints in time order (file order among equal times), the first at
/// time 0 (the default setpoint when there is none); refuses a setpoint whose
/// equilibrium cables cannot hold (companion Remark 6).
std::vector<SetpointEvent> read_setpoints(TomlTable& timeline, const Model& model, double run_end);

/// The disturbances in time order.
std::vector<DisturbanceEvent> read_disturbances(TomlTable& timeline, double run_end);

}  // namespace barsim
