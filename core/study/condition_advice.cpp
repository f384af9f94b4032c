// What to change when a condition of the theory fails: the keys, the bound and
// the direction of each move, read off the condition's margin: no equation of
// its own (the conditions are core/control's and core/analysis').

#include "core/study/condition_advice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

namespace barsim {
namespace {

/// The margin of the design condition named `name` with these base gains.
std::optional<double> margin_of(const Model& model, const BaseGains& base, const std::string& name) {
  for (const Condition& c : design_conditions(model, base)) {
    if (c.name == name) return c.margin();
  }
  return std::nullopt;
}

/// A base gain and which way moving it helps the condition: +1 raising it, -1 lowering it.
struct Move {
  std::string_view key;
  int helps = 0;
};

/// The base gains the condition's margin depends on, each with the way
/// that widens the margin: the sign of d margin / d gain, by a forward
/// difference (the conditions are rational in the gains, so the sign is
/// exact away from a zero of the derivative).
std::vector<Move> moves_of(const Model& model, const BaseGains& base, const Condition& c) {
  std::vector<Move> out;
  const std::optional<double> m0 = margin_of(model, base, c.name);
  if (!m0) return out;  // not a condition on the base gains (the input bound)
  for (const GainKey<BaseGains>& k : kBaseGainKeys) {
    const double value = base.*k.member;
    if (!std::isfinite(value)) continue;  // k_r of fully-actuated vehicles
    const double step = 1e-6 * std::max(std::abs(value), 1e-3);
    BaseGains moved = base;
    moved.*k.member += step;
    const std::optional<double> m1 = margin_of(model, moved, c.name);
    // A relative move of 1e-6 that changes the margin by less than round-off: no dependence.
    if (!m1 || std::abs(*m1 - *m0) <= 1e-12 * std::max(1.0, std::abs(*m0))) continue;
    out.push_back({k.key, *m1 > *m0 ? 1 : -1});
  }
  // The gain on the left first: it is the one the bound is about.
  std::stable_partition(out.begin(), out.end(), [&](const Move& m) { return m.key == c.key; });
  return out;
}

/// The vehicle whose gain `key` is not positive (a failing sign condition of Remark 24) and that gain, if one is.
std::optional<std::pair<int, double>> non_positive_gain(const StabilityReport& r, std::string_view key) {
  for (const GainKey<VehicleGains>& k : kVehicleGainKeys) {
    if (k.key != key) continue;
    for (int j = 0; j < kVehicles; ++j) {
      if (!(r.gains[j].*k.member > 0.0)) return std::pair{j, r.gains[j].*k.member};
    }
  }
  return std::nullopt;
}

/// "kd_x of vehicle 2 is -0.4" or "k_r is 2, companion (88) needs it above 3.5".
std::string what_fails(const StabilityReport& r, const Condition& c) {
  if (c.kind == "sign") {
    if (const auto gain = non_positive_gain(r, c.key)) {
      return fmt::format("{} of vehicle {} is {:.4g}", c.key, gain->first + 1, gain->second);
    }
  }
  return fmt::format("{} is {:.4g}, {} needs it {} {:.4g}", c.key, c.lhs, c.equation, c.greater ? "above" : "below",
                     c.rhs);
}

std::string advice_of(const Scenario& s, const StabilityReport& r, const Condition& c, const std::vector<Move>& moves) {
  if (c.holds) return "";
  if (c.key.empty()) {
    return fmt::format(
        "{}: the limits let the input deviate by {:.4g} N from a feedforward of {:.4g} N: lower the "
        "[control.saturation] limits or the gains",
        c.name, c.lhs, c.rhs);
  }
  const bool designed = s.control.mode == GainMode::kDesigned;
  std::vector<std::string> ways;
  for (const Move& m : moves) {
    const char* way = m.helps > 0 ? "raise" : "lower";
    if (m.key != c.key) {
      ways.push_back(fmt::format("{} {}{}", way, designed ? "" : "the vehicles' ", m.key));
    } else if (designed) {
      ways.push_back(fmt::format("{} {} {} {:.4g}", way, m.key, c.greater ? "above" : "below", c.rhs));
    } else {
      ways.push_back(fmt::format("{} the vehicles' {} until the base {} they imply is {} {:.4g}", way, m.key, m.key,
                                 c.greater ? "above" : "below", c.rhs));
    }
  }
  return fmt::format("{}: {}", what_fails(r, c), fmt::join(ways, ", or "));
}

std::string keys_of(const Scenario& s, const Condition& c, const std::vector<Move>& moves) {
  if (c.key.empty()) return "[control.saturation], the gains";
  std::vector<std::string_view> keys;
  for (const Move& m : moves) keys.push_back(m.key);
  const char* where = s.control.mode == GainMode::kDesigned ? "[control]" : "[[control.vehicle]]";
  return fmt::format("{} {}", where, fmt::join(keys, ", "));
}

}  // namespace

std::vector<ConditionCheck> check_conditions(const Scenario& s, const StabilityReport& r) {
  std::vector<ConditionCheck> out;
  for (const Condition& c : r.conditions) {
    const std::vector<Move> moves = moves_of(s.model, r.base, c);
    out.push_back({c, keys_of(s, c, moves), advice_of(s, r, c, moves)});
  }
  return out;
}

}  // namespace barsim
