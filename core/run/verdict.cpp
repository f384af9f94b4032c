// The verdict words of summary.json (docs/analysis.md, "Settled and
// converged"): how far the bar is from a target against the [verdict] bands: no
// equation.

#include "core/run/verdict.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/model/units.hpp"

namespace barsim {
namespace {

/// One band: its name, the deviation's magnitude and the band in the units printed.
struct BandCheck {
  const char* name;
  double value, band;
  const char* unit;
  const char* sentence;  ///< "{value}", "{unit}": what the bar does while outside
};

std::array<BandCheck, 5> checks(const BarDeviation& d, const VerdictSettings& b) {
  return {{
      {"position", d.position, b.position_band, "m", "the bar is still up to {:.3g} {} from its setpoint"},
      {"yaw", std::abs(d.yaw) * kDegreesPerRadian, b.angle_band * kDegreesPerRadian, "deg",
       "the bar's yaw is still up to {:.3g} {} off its setpoint"},
      {"pitch", std::abs(d.pitch) * kDegreesPerRadian, b.angle_band * kDegreesPerRadian, "deg",
       "the bar's pitch is still up to {:.3g} {} off its setpoint"},
      {"speed", d.speed, b.speed_band, "m/s", "the bar still moves, at up to {:.3g} {}"},
      {"angular rate", d.angular_rate * kDegreesPerRadian, b.angular_rate_band * kDegreesPerRadian, "deg/s",
       "the bar still turns, at up to {:.3g} {}"},
  }};
}

}  // namespace

double yaw_of(const Vector3& n) { return std::atan2(n(1), n(0)); }
double pitch_of(const Vector3& n) { return std::asin(std::clamp(n(2) / n.norm(), -1.0, 1.0)); }
double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

double BarDeviation::angle() const { return std::max(std::abs(yaw), std::abs(pitch)); }

BarDeviation deviation_of(const MechanicalState& x, const PoseSetpoint& target) {
  return {(x.p() - target.p_W).norm(), angle_difference(yaw_of(x.n()), target.yaw),
          angle_difference(pitch_of(x.n()), target.pitch), x.v().norm(), x.w().norm()};
}

BarDeviation worst_of(const BarDeviation& a, const BarDeviation& b) {
  return {std::max(a.position, b.position), std::max(std::abs(a.yaw), std::abs(b.yaw)),
          std::max(std::abs(a.pitch), std::abs(b.pitch)), std::max(a.speed, b.speed),
          std::max(a.angular_rate, b.angular_rate)};
}

bool inside(const BarDeviation& d, const VerdictSettings& bands) {
  // Once per recorded step: no names, no allocation.
  const std::array<BandCheck, 5> all = checks(d, bands);
  return std::all_of(all.begin(), all.end(), [](const BandCheck& c) { return c.value < c.band; });
}

std::vector<std::string> bands_left(const BarDeviation& d, const VerdictSettings& bands) {
  std::vector<std::string> out;
  for (const BandCheck& c : checks(d, bands)) {
    if (!(c.value < c.band)) out.emplace_back(c.name);
  }
  return out;
}

std::string outside_reason(const BarDeviation& d, const VerdictSettings& bands) {
  const std::array<BandCheck, 5> all = checks(d, bands);
  const BandCheck& worst = *std::max_element(all.begin(), all.end(), [](const BandCheck& a, const BandCheck& b) {
    return a.value / a.band < b.value / b.band;
  });
  return fmt::format("{} in the last {:g} s window (band {:g} {})",
                     fmt::format(fmt::runtime(worst.sentence), worst.value, worst.unit), bands.window, worst.band,
                     worst.unit);
}

std::string not_judged_reason(double length, const VerdictSettings& bands) {
  return fmt::format("not judged: {:.3g} s left, the window is {:g} s", length, bands.window);
}

nlohmann::json tolerances_json(const VerdictSettings& b) {
  return {{"position_m", b.position_band},
          {"angle_deg", b.angle_band * kDegreesPerRadian},
          {"speed_m_s", b.speed_band},
          {"angular_rate_deg_s", b.angular_rate_band * kDegreesPerRadian},
          {"window_s", b.window}};
}

nlohmann::json deviation_json(const BarDeviation& d) {
  return {{"position_error_m", d.position},
          {"yaw_error_deg", std::abs(d.yaw) * kDegreesPerRadian},
          {"pitch_error_deg", std::abs(d.pitch) * kDegreesPerRadian},
          {"speed_m_s", d.speed},
          {"angular_rate_deg_s", d.angular_rate * kDegreesPerRadian}};
}

}  // namespace barsim
