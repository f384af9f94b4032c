// The [control] table of a scenario file (docs/scenario.md, [control]): the
// gains, designed or per vehicle, the mass estimates, the saturation and
// the believed model they are designed for.
#pragma once

#include "core/control/controller_design.hpp"
#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

/// What [control] says: the controllers' design and the model it is for.
struct ControlReading {
  Model believed;  ///< [control.believed] over the world's values: what the controllers use
  ControllerDesign design;
};

/// Reads [control] and refuses, naming the key, gains that do not belong to
/// the mode, an integral saturation too small to carry what the feedforward
/// misses (companion eq. 51) and limits whose input bound (companion eqs.
/// 49-50) lets a thrust vanish.
ControlReading read_control(TomlTable& top, const Model& world);

}  // namespace barsim
