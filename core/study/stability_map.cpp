// A stability map: the analysis of core/analysis on a grid of two of a
// scenario's numbers: no equation of its own.

#include "core/study/stability_map.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "core/analysis/stability_report.hpp"
#include "core/model/units.hpp"
#include "core/sim/event_limits.hpp"

namespace barsim {
namespace {

double number_in(const std::string& text, const std::string& what, const std::string& axis) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v)) {
    throw ScenarioError(fmt::format("{}: {} \"{}\" is not a finite number", axis, what, text));
  }
  return v;
}

/// The setpoint of the point: the scenario's, with the setpoint keys applied.
PoseSetpoint setpoint_at(const Scenario& s, int number, const std::vector<KeyValue>& setpoint_keys) {
  PoseSetpoint sp = s.setpoints.at(static_cast<std::size_t>(number - 1)).setpoint;
  for (const auto& [key, value] : setpoint_keys) {
    if (key == "pitch_deg") sp.pitch = value * kRadiansPerDegree;
    if (key == "normal_force") sp.normal_force = value;
    if (key == "normal_force_ratio") sp.normal_force = value * s.model.m() * s.model.g() / 2.0;
  }
  return sp;
}

}  // namespace

MapAxis parse_map_axis(const std::string& text) {
  const auto equals = text.find('=');
  const std::string axis = fmt::format("axis \"{}\"", text);
  if (equals == std::string::npos || equals == 0) throw ScenarioError(axis + ": expected KEY=LO:HI:N");
  MapAxis a;
  a.key = text.substr(0, equals);
  const std::string range = text.substr(equals + 1);
  const auto c1 = range.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : range.find(':', c1 + 1);
  if (c2 == std::string::npos) throw ScenarioError(axis + ": expected KEY=LO:HI:N");
  a.lo = number_in(range.substr(0, c1), "LO", axis);
  a.hi = number_in(range.substr(c1 + 1, c2 - c1 - 1), "HI", axis);
  const double n = number_in(range.substr(c2 + 1), "N", axis);
  if (!(a.lo < a.hi)) throw ScenarioError(fmt::format("{}: expected LO < HI, got {} and {}", axis, a.lo, a.hi));
  if (n != std::floor(n) || n < 2 || n > 10000) {
    throw ScenarioError(fmt::format("{}: expected N an integer from 2 to 10000, got {}", axis, n));
  }
  a.n = static_cast<int>(n);
  return a;
}

bool is_setpoint_key(const std::string& key) {
  return key == "pitch_deg" || key == "normal_force" || key == "normal_force_ratio";
}

StabilityMap::StabilityMap(const ScenarioVariation& scenario, MapAxis x, MapAxis y, int setpoint)
    : scenario_(scenario), x_(std::move(x)), y_(std::move(y)), setpoint_(setpoint) {
  if (x_.key == y_.key) throw ScenarioError(fmt::format("both axes are {}: expected two different keys", x_.key));
  if (static_cast<long>(x_.n) * y_.n > kMaxMapPoints) {
    throw ScenarioError(fmt::format("{} x {} points: expected at most {} in one map", x_.n, y_.n, kMaxMapPoints));
  }
  if (x_.key.find("normal_force") == 0 && y_.key.find("normal_force") == 0) {
    throw ScenarioError("normal_force and normal_force_ratio are one number: map it against something else");
  }
  // Every key is the scenario's: set it to the lowest value of its axis (a
  // key the file does not have fails as an unknown key, whatever the value).
  std::vector<KeyValue> file_keys;
  for (const MapAxis* a : {&x_, &y_}) {
    if (!is_setpoint_key(a->key)) file_keys.emplace_back(a->key, scenario_.value(a->key).value_or(a->lo));
  }
  Scenario own = [&] {
    try {
      return scenario_.with(file_keys);
    } catch (const ScenarioError& e) {
      if (std::string(e.what()).find("unknown key") == std::string::npos) return scenario_.with({});
      throw;
    }
  }();
  if (setpoint_ > static_cast<int>(own.setpoints.size())) {
    throw ScenarioError(fmt::format("--setpoint {}: the timeline of {} has {} setpoint(s)", setpoint_,
                                    scenario_.source(), own.setpoints.size()));
  }
  for (const Condition& c : stability_conditions(own.model, own.control.vehicles)) conditions_.push_back(c.name);
}

std::optional<double> StabilityMap::own_value(const MapAxis& axis) const {
  if (!is_setpoint_key(axis.key)) return scenario_.value(axis.key);
  const Scenario s = scenario_.with({});
  const PoseSetpoint& sp = s.setpoints.at(static_cast<std::size_t>(setpoint_ - 1)).setpoint;
  if (axis.key == "pitch_deg") return sp.pitch / kRadiansPerDegree;
  if (axis.key == "normal_force") return sp.normal_force;
  return sp.normal_force / (s.model.m() * s.model.g() / 2.0);
}

MapPoint StabilityMap::evaluate(double x, double y) const {
  MapPoint p;
  p.x = x;
  p.y = y;
  p.margins.assign(conditions_.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<KeyValue> file_keys, setpoint_keys;
  for (const auto& [key, value] : {KeyValue{x_.key, x}, KeyValue{y_.key, y}}) {
    (is_setpoint_key(key) ? setpoint_keys : file_keys).emplace_back(key, value);
  }
  try {
    const Scenario s = scenario_.with(file_keys);
    SetpointEvent event = s.setpoints.at(static_cast<std::size_t>(setpoint_ - 1));
    event.setpoint = setpoint_at(s, setpoint_, setpoint_keys);
    if (const auto limit = setpoint_problem(event, s.simulation.duration)) {  // the limits of a setpoint in a file
      p.status = fmt::format("invalid: setpoint {}: {}", setpoint_, limit->message());
      return p;
    }
    const PoseSetpoint& sp = event.setpoint;
    if (const auto problem = equilibrium_problem(s.model, sp)) {
      p.status = "no equilibrium: " + *problem;
      return p;
    }
    const EquilibriumStability e =
        analyze_equilibrium(s.model, s.believed, s.control.vehicles, sp, s.analysis_lambda, false);
    p.hurwitz = e.hurwitz;
    p.max_real_part = e.max_real_part;
    for (const Condition& c : stability_conditions(s.model, s.control.vehicles)) {
      for (std::size_t k = 0; k < conditions_.size(); ++k) {
        if (conditions_[k] == c.name) p.margins[k] = c.margin();
      }
    }
  } catch (const ScenarioError& e) {
    p.status = fmt::format("invalid: {}", e.what());
  } catch (const std::exception& e) {  // a bar set vertical, a degenerate model, ...
    p.status = fmt::format("not analysed: {}", e.what());
  }
  return p;
}

std::vector<MapPoint> StabilityMap::evaluate_all(int jobs, std::atomic<int>* done) const {
  const int total = x_.n * y_.n;
  std::vector<MapPoint> points(static_cast<std::size_t>(total));
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int k = next++; k < total; k = next++) {
      points[static_cast<std::size_t>(k)] = evaluate(x_.value(k % x_.n), y_.value(k / x_.n));
      if (done != nullptr) ++*done;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, jobs); ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  return points;
}

}  // namespace barsim
