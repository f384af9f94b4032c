// Reads a file's [control] table; it implements no equation (the checks call
// core/control: companion eqs. 49-51).
#include "core/scenario/control_reader.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/control/integral_equilibrium.hpp"
#include "core/scenario/believed_reader.hpp"
#include "core/scenario/vehicle_entries.hpp"

namespace barsim {
namespace {

/// Reads every gain of a key table (base or per-vehicle gains), each required.
template <typename Gains, size_t N>
Gains read_gains(TomlTable& t, const std::array<GainKey<Gains>, N>& keys) {
  Gains g;
  for (const GainKey<Gains>& k : keys) {
    g.*k.member = t.number(k.key, std::nullopt, k.positive ? NumberRange::positive() : NumberRange::any());
  }
  return g;
}

/// Refuses, with why, any key of the table that is in t.
template <typename Gains, size_t N>
void refuse_gain_keys(TomlTable& t, const std::array<GainKey<Gains>, N>& keys, std::string_view why) {
  for (const GainKey<Gains>& k : keys) {
    if (t.has(k.key)) t.fail(k.key, why);
  }
}

/// The gains of a key table, k_r refused and ideal when the vehicles the
/// table is for are all fully actuated.
template <typename Gains, size_t N>
Gains read_gains_for(TomlTable& t, const std::array<GainKey<Gains>, N>& keys, bool ideal_attitude) {
  if (!ideal_attitude) return read_gains(t, keys);
  if (t.has("k_r")) t.fail("k_r", "is not used by a fully actuated vehicle (actuation = \"full\"): leave it out");
  Gains g;
  for (const GainKey<Gains>& k : keys) {
    g.*k.member = k.key == "k_r" ? kIdealAttitudeGain : t.number(k.key, std::nullopt, NumberRange::any());
  }
  return g;
}

SaturationLimits read_saturation(TomlTable& control) {
  SaturationLimits s;
  std::optional<TomlTable> t = control.table("saturation");
  if (!t) return s;
  for (const SaturationChannel& c : kSaturationChannels) {
    s.*c.member = t->number(c.key, kNoSaturation, NumberRange::positive());
  }
  t->reject_unknown_keys();
  return s;
}

/// Refuses an integral saturation that cannot supply what a vehicle's
/// feedforward misses at the equilibrium (companion eq. 51).
void check_integral_saturation(TomlTable& control, const Model& model, const ControllerDesign& d) {
  for (int i = 0; i < kVehicles; ++i) {
    const double needed = std::abs(missing_acceleration(model, i, d.bar_mass_estimate, d.vehicle_mass_estimates[i]));
    if (!(needed < d.saturation.integral)) {
      control.fail("saturation", fmt::format("integral = {} m/s^2 cannot carry what vehicle {}'s feedforward "
                                             "misses ({} m/s^2); expected integral > {}",
                                             d.saturation.integral, i + 1, needed, needed));
    }
  }
}

void check_input_bound(TomlTable& control, const Model& model, const ControllerDesign& d) {
  if (const std::optional<InputBoundExcess> e = input_bound_excess(model, controllers_of(model, d))) {
    control.fail("saturation",
                 fmt::format("the limits let vehicle {}'s input deviate by up to {:.4g} N from its feedforward "
                             "{:.4g} N, so its thrust could vanish: expected the bound of companion eqs. 49-50 "
                             "below {:.4g} N (smaller limits or gains)",
                             e->vehicle + 1, e->bound, e->feedforward, e->feedforward));
  }
}

}  // namespace

ControlReading read_control(TomlTable& top, const Model& world) {
  std::optional<TomlTable> control = top.table("control");
  if (!control) top.fail("control", "missing required table [control] (gains)");
  const Model model = read_believed(*control, world);
  ControllerDesign d;
  const std::string mode = control->text("gains", "designed", {"designed", "explicit"});
  d.mode = mode == "explicit" ? GainMode::kExplicit : GainMode::kDesigned;
  if (d.mode == GainMode::kExplicit) {
    refuse_gain_keys(*control, kBaseGainKeys,
                     "base gains are not used with gains = \"explicit\"; give each vehicle's gains in "
                     "[[control.vehicle]] instead");
  }
  d.bar_mass_estimate = control->number("bar_mass_estimate", 0.0, NumberRange::non_negative());
  d.saturation = read_saturation(*control);
  d.vehicle_mass_estimates = {model.m_vehicle(0), model.m_vehicle(1)};
  for_each_vehicle_entry(*control, "vehicle", d.mode == GainMode::kExplicit, [&](int i, TomlTable& entry) {
    const auto k = static_cast<size_t>(i);
    d.vehicle_mass_estimates[k] = entry.number("mass_estimate", model.m_vehicle(i), NumberRange::positive());
    d.fully_actuated[k] = entry.text("actuation", "under", {"under", "full"}) == "full";
    if (d.mode == GainMode::kExplicit) {
      d.gains[k] = read_gains_for(entry, kVehicleGainKeys, d.fully_actuated[k]);
    } else {
      refuse_gain_keys(entry, kVehicleGainKeys, "per-vehicle gains need [control] gains = \"explicit\"");
    }
    entry.reject_unknown_keys();
  });
  if (d.mode == GainMode::kDesigned) {
    d.base = read_gains_for(*control, kBaseGainKeys, d.fully_actuated[0] && d.fully_actuated[1]);
  }
  check_integral_saturation(*control, model, d);
  check_input_bound(*control, model, d);
  control->reject_unknown_keys();
  return ControlReading{model, d};
}

}  // namespace barsim
