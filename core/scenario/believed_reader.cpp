// Reads [control.believed]; it implements no equation (the controllers it
// feeds are designed in core/control).
#include "core/scenario/believed_reader.hpp"

#include <fmt/format.h>

#include "core/scenario/vehicle_entries.hpp"

namespace barsim {

Model read_believed(TomlTable& control, const Model& world) {
  ModelParameters p = world.parameters();
  std::optional<TomlTable> believed = control.table("believed");
  if (!believed) return world;
  p.bar.mass = believed->number("bar_mass", p.bar.mass, NumberRange::positive());
  p.bar.inertia = believed->number("bar_inertia", p.bar.inertia, NumberRange::positive());
  for_each_vehicle_entry(*believed, "vehicle", false, [&](int i, TomlTable& entry) {
    VehicleParameters& v = p.vehicle[static_cast<size_t>(i)];
    v.mass = entry.number("mass", v.mass, NumberRange::positive());
    v.cable_length = entry.number("cable_length", v.cable_length, NumberRange::positive());
    v.attachment = entry.number("attachment", v.attachment, NumberRange::any());
    entry.reject_unknown_keys();
  });
  if (!(p.vehicle[0].attachment * p.vehicle[1].attachment < 0.0)) {
    believed->fail("vehicle", fmt::format("believed attachments d1 = {} and d2 = {} are invalid: expected non-zero "
                                          "values of opposite signs, as in [world]",
                                          p.vehicle[0].attachment, p.vehicle[1].attachment));
  }
  believed->reject_unknown_keys();
  return Model(p);
}

}  // namespace barsim
