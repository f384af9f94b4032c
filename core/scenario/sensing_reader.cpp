// Reads the [sensing] table and the vehicles' `sensing` sub-tables of a
// scenario file: no equation.

#include "core/scenario/sensing_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>

#include "core/scenario/vehicle_entries.hpp"

namespace barsim {
namespace {

/// value / unit when it is a whole number (within 1e-9 relative), else empty.
std::optional<std::int64_t> whole_multiple(double value, double unit) {
  const double q = value / unit;
  const double n = std::round(q);
  if (std::abs(q - n) > 1e-9 * std::max(1.0, n)) return std::nullopt;
  return static_cast<std::int64_t>(n);
}

int read_period_steps(TomlTable& t, int fallback, double h) {
  t.accept("rate");  // a key of the table, given or not (a misspelling's nearest key)
  if (!t.has("rate")) return fallback;
  const double control_rate = 1.0 / h;
  const double rate = t.number("rate", std::nullopt, NumberRange::positive());
  if (rate > control_rate * (1.0 + 1e-9)) {
    t.fail("rate", fmt::format("rate {:g} Hz is above the control rate {:g} Hz (control_period {:g} s): use {:g} Hz "
                               "or a divisor of it",
                               rate, control_rate, h, control_rate));
  }
  const std::optional<std::int64_t> divisor = whole_multiple(control_rate, rate);
  if (!divisor) {
    const double below = std::floor(control_rate / rate);  // >= 1: the rate is at most the control rate
    t.fail("rate",
           fmt::format("rate {:g} Hz does not divide the control rate {:g} Hz (control_period {:g} s): use "
                       "{:g} or {:g} (the control rate / {:g} or / {:g})",
                       rate, control_rate, h, control_rate / below, control_rate / (below + 1.0), below, below + 1.0));
  }
  return static_cast<int>(*divisor);
}

int read_latency_steps(TomlTable& t, int fallback, double h) {
  t.accept("latency");
  if (!t.has("latency")) return fallback;
  const double latency = t.number("latency", std::nullopt, NumberRange::non_negative());
  const std::optional<std::int64_t> steps = whole_multiple(latency, h);
  if (!steps) {
    const double below = std::floor(latency / h);
    t.fail("latency", fmt::format("latency {:g} s is not a whole number of control periods ({:g} s): use {:g} or {:g}",
                                  latency, h, below * h, (below + 1.0) * h));
  }
  if (*steps > kMaxLatencySteps) {
    t.fail_value("latency", fmt::format("at most {} control periods ({:g} s at control_period = {:g} s)",
                                        kMaxLatencySteps, static_cast<double>(kMaxLatencySteps) * h, h));
  }
  return static_cast<int>(*steps);
}

RateEstimator read_estimator(TomlTable& t, RateEstimator fallback) {
  const std::string names[] = {"none", "finite_difference", "kalman"};
  const std::string given = t.text("estimator", names[static_cast<int>(fallback)], {names[0], names[1], names[2]});
  for (int e = 0; e < 3; ++e) {
    if (given == names[e]) return static_cast<RateEstimator>(e);
  }
  return fallback;  // text() admits only the names
}

/// The keys of a sensing table, each defaulting to base's.
SensingSettings read_keys(TomlTable& t, const SensingSettings& base, double h) {
  SensingSettings s = base;
  s.period_steps = read_period_steps(t, base.period_steps, h);
  s.latency_steps = read_latency_steps(t, base.latency_steps, h);
  s.position_noise = t.number("position_noise", base.position_noise, NumberRange::non_negative());
  s.angle_noise = t.number("angle_noise", base.angle_noise, NumberRange::non_negative());
  s.velocity_noise = t.number("velocity_noise", base.velocity_noise, NumberRange::non_negative());
  s.angular_rate_noise = t.number("angular_rate_noise", base.angular_rate_noise, NumberRange::non_negative());
  s.position_bias = t.vector3("position_bias", base.position_bias);
  s.angle_bias = t.number("angle_bias", base.angle_bias, NumberRange::any());
  s.estimator = read_estimator(t, base.estimator);
  s.process_noise = t.number("process_noise", base.process_noise, NumberRange::positive());
  t.reject_unknown_keys();
  return s;
}

}  // namespace

std::array<SensingSettings, kVehicles> read_sensing(TomlTable& top, double control_period) {
  SensingSettings base;
  if (std::optional<TomlTable> t = top.table("sensing")) base = read_keys(*t, base, control_period);
  std::array<SensingSettings, kVehicles> out{base, base};
  // The entries were read with [world]; only their `sensing` tables are read here.
  if (std::optional<TomlTable> world = top.table("world")) {
    for_each_vehicle_entry(*world, "vehicle", false, [&](int i, TomlTable& entry) {
      if (std::optional<TomlTable> own = entry.table("sensing")) {
        out[static_cast<std::size_t>(i)] = read_keys(*own, base, control_period);
      }
    });
  }
  return out;
}

}  // namespace barsim
