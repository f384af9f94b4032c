// Reads [world.bar] (with its drag) and the cables' attachments from a
// scenario file: no equation.

#include "core/scenario/bar_reader.hpp"

#include <fmt/format.h>

#include <cmath>

namespace barsim {

BarShape read_bar(TomlTable& bar) {
  BarShape b;
  BarParameters& p = b.parameters;
  p.mass = bar.number("mass", std::nullopt, NumberRange::positive());
  bar.accept("length");
  if (bar.has("length")) b.length = bar.number("length", std::nullopt, NumberRange::positive());
  const double L = b.length.value_or(0.0);
  const std::optional<double> rod = b.length ? std::optional(p.mass * L * L / 12.0) : std::nullopt;  // uniform
  p.inertia = bar.number("inertia", rod, NumberRange::positive());
  const double most = p.mass * L * L / 4.0;  // all the mass at the tips, L/2 from the centre
  if (b.length && p.inertia > most) {
    bar.fail_value("inertia", fmt::format("at most mass * length^2 / 4 = {:.6g} kg m^2, the inertia of a {} m bar "
                                          "with all its mass at the tips",
                                          most, L));
  }
  b.drag_per_length = bar.number("drag_per_length", 0.0, NumberRange::non_negative());
  if (b.drag_per_length > 0.0 && !b.length) {
    bar.fail("drag_per_length",
             "needs [world.bar] length: the bar's drag is integrated along its length, centred "
             "on its centre of mass");
  }
  bar.reject_unknown_keys();
  return b;
}

double read_attachment(TomlTable& vehicle, const BarShape& bar, int i) {
  if (!bar.length) return vehicle.number("attachment", std::nullopt, NumberRange::any());
  const double half = *bar.length / 2.0;
  const double d = vehicle.number("attachment", i == 0 ? half : -half, NumberRange::any());
  if (std::abs(d) > half) {
    vehicle.fail_value("attachment", fmt::format("|attachment| <= length / 2 = {} m: the cable is attached on the "
                                                 "bar, whose tips are at -{} m and +{} m",
                                                 half, half, half));
  }
  return d;
}

}  // namespace barsim
