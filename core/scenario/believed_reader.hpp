// [control.believed]: the model the controllers are designed for and run
// on, when it differs from the world the plant integrates (docs/scenario.md,
// [control.believed]).
#pragma once

#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

/// The world's model with the values [control.believed] overrides: bar_mass,
/// bar_inertia and, in [[control.believed.vehicle]] entries keyed by id,
/// mass, cable_length and attachment. Without the table, the world itself.
/// Refuses attachments that are not of opposite signs and unknown keys.
Model read_believed(TomlTable& control, const Model& world);

}  // namespace barsim
