// [world.bar] and where the cables hold it: the bar's mass, inertia and
// optional length, and each vehicle's attachment, which a length puts at
// the bar's tips by default (docs/scenario.md, [world.bar]).
#pragma once

#include <optional>

#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

struct BarShape {
  BarParameters parameters;      ///< m, J
  std::optional<double> length;  ///< L [m]; empty when the file gives none
  double drag_per_length = 0.0;  ///< c_b [N s/m per m]; needs a length
};

/// mass, length and inertia; without inertia, a length gives that of a
/// uniform rod, J = m L^2 / 12. Refuses an inertia above m L^2 / 4 (all the
/// mass at the tips), a drag_per_length without a length (the drag is
/// integrated along the bar) and unknown keys.
BarShape read_bar(TomlTable& bar);

/// Vehicle i's attachment d_i [m] (i = 0, 1) from its [[world.vehicle]]
/// entry: by default at a tip of a bar of known length (d_1 = +L/2,
/// d_2 = -L/2), and never beyond a tip.
double read_attachment(TomlTable& vehicle, const BarShape& bar, int i);

}  // namespace barsim
