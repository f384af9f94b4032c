// Reads the [verdict] table of a scenario file: no equation.

#include "core/scenario/verdict_settings.hpp"

#include <fmt/format.h>

namespace barsim {

VerdictSettings read_verdict(TomlTable& top, double control_period) {
  VerdictSettings v;
  std::optional<TomlTable> t = top.table("verdict");
  if (!t) return v;
  v.position_band = t->number("position_band", v.position_band, NumberRange::positive());
  v.angle_band =
      t->number("angle_band_deg", v.angle_band * kDegreesPerRadian, NumberRange::positive()) * kRadiansPerDegree;
  v.speed_band = t->number("speed_band", v.speed_band, NumberRange::positive());
  v.angular_rate_band =
      t->number("angular_rate_band_deg", v.angular_rate_band * kDegreesPerRadian, NumberRange::positive()) *
      kRadiansPerDegree;
  v.window = t->number("window", v.window, NumberRange::positive());
  if (v.window / control_period > kMaxWindowSteps) {
    t->fail_value("window", fmt::format("at most {:g} control periods ({:g} s at control_period = {:g} s): the "
                                        "summary keeps every sample of the window",
                                        kMaxWindowSteps, kMaxWindowSteps * control_period, control_period));
  }
  t->reject_unknown_keys();
  return v;
}

}  // namespace barsim
