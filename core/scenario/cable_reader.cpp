// Reads the [cables] table and [initial] cable_extent of a scenario file: no
// equation.

#include "core/scenario/cable_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

namespace barsim {

CablesTable read_cables(TomlTable& top) {
  CablesTable out;
  CableSettings& c = out.settings;
  std::optional<TomlTable> t = top.table("cables");
  if (!t) return out;
  if (t->text("model", "hybrid", {"hybrid", "rigid"}) == "rigid") {
    c.model = CableModel::kRigid;
    out.rigid_line = t->line_of("model");
  }
  c.restitution = t->number("restitution", c.restitution, NumberRange::between(0.0, 1.0));
  c.min_rebound_speed = t->number("min_rebound_speed", c.min_rebound_speed, NumberRange::positive());
  c.event_tolerance = t->number("event_tolerance", c.event_tolerance, {0.0, kMaxEventTolerance, false, true});
  t->reject_unknown_keys();
  return out;
}

std::array<double, kVehicles> read_cable_extent(TomlTable& initial, const CablesTable& cables) {
  const std::vector<double> extent =
      initial.number_array("cable_extent", kVehicles, std::vector<double>(kVehicles, 1.0), {0.0, 1.0, false, true});
  const bool slack_start = std::any_of(extent.begin(), extent.end(), [](double e) { return e < 1.0; });
  if (slack_start && cables.rigid_line) {
    initial.fail_value("cable_extent",
                       fmt::format("1 for each cable with cables.model = \"rigid\" (line {}): a rigid cable cannot "
                                   "start slack; give cables.model = \"hybrid\" for a cable slack at the start",
                                   *cables.rigid_line));
  }
  return {extent[0], extent[1]};
}

}  // namespace barsim
