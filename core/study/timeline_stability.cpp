// The stability verdict of a scenario: the closed loop linearised at the
// equilibrium of every setpoint of its timeline (companion eq. 23, Remark 6)
// and one verdict line: no equation of its own.

#include "core/study/timeline_stability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <utility>

#include "core/model/units.hpp"

namespace barsim {
namespace {

/// "setpoint 4 ("tilt")", or "setpoint 4" without a label.
std::string setpoint_name(const SetpointStability& s) {
  return s.label.empty() ? fmt::format("setpoint {}", s.sequence)
                         : fmt::format("setpoint {} (\"{}\")", s.sequence, s.label);
}

/// The cables' tension margin over the setpoints: T_i* > 0 at every
/// equilibrium (companion eq. 23, Remark 6); the parser refuses a file
/// without it, so it holds here, and its margin says how close it came.
ConditionCheck tension_margin(const std::vector<SetpointStability>& setpoints) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const SetpointStability& s : setpoints) {
    lowest = std::min({lowest, s.equilibrium.tension[0], s.equilibrium.tension[1]});
  }
  Condition c{"T_i* > 0 at every setpoint's equilibrium (taut cables)",
              "companion eq. 23, Remark 6",
              "margin",
              lowest,
              0.0,
              lowest > 0.0,
              true,
              ""};
  return {c, "[[timeline.setpoint]] pitch_deg, normal_force", ""};
}

}  // namespace

std::string eigenvalue_text(std::complex<double> e) {
  if (e.imag() == 0.0) return fmt::format("{:+.3g} 1/s", e.real());
  return fmt::format("{:+.3g} +- {:.3g}i 1/s", e.real(), std::abs(e.imag()));
}

std::string SetpointStability::verdict() const {
  if (!stable()) return "unstable";
  return lowest_damping_ratio() < kPoorDampingRatio ? "poorly damped" : "stable";
}

bool TimelineStability::stable() const {
  return std::all_of(setpoints.begin(), setpoints.end(), [](const SetpointStability& s) { return s.stable(); });
}

std::vector<std::uint32_t> TimelineStability::unstable_setpoints() const {
  std::vector<std::uint32_t> out;
  for (const SetpointStability& s : setpoints) {
    if (!s.stable()) out.push_back(s.sequence);
  }
  return out;
}

double TimelineStability::max_real_part() const {
  double out = -std::numeric_limits<double>::infinity();
  for (const SetpointStability& s : setpoints) out = std::max(out, s.equilibrium.max_real_part);
  return out;
}

std::string TimelineStability::verdict() const {
  const auto first =
      std::find_if(setpoints.begin(), setpoints.end(), [](const SetpointStability& s) { return !s.stable(); });
  if (first == setpoints.end()) {
    const std::string where = setpoints.size() > 1     ? fmt::format("all {} setpoints", setpoints.size())
                              : timeline_setpoints > 1 ? fmt::format("setpoint {}", setpoints[0].sequence)
                                                       : std::string("its setpoint");
    const auto poor = std::count_if(setpoints.begin(), setpoints.end(),
                                    [](const SetpointStability& s) { return s.verdict() == "poorly damped"; });
    if (poor == 0) return "stable at " + where;
    if (setpoints.size() == 1) return fmt::format("stable at {}, but poorly damped (see the warnings)", where);
    return fmt::format("stable at {}, poorly damped at {} of them (see the warnings)", where, poor);
  }
  std::string line =
      fmt::format("unstable at {}: eigenvalue {}", setpoint_name(*first), eigenvalue_text(first->slowest().eigenvalue));
  const std::size_t more = unstable_setpoints().size() - 1;
  if (more > 0) line += fmt::format(" (and at {} more setpoint{})", more, more == 1 ? "" : "s");
  return line;
}

std::vector<std::string> TimelineStability::warnings() const {
  // One warning per poorly damped mode, naming every setpoint that shares it
  // (the setpoints of equal pitch and normal force share their modes).
  std::vector<std::pair<const ClosedLoopMode*, std::vector<std::string>>> found;
  for (const SetpointStability& s : setpoints) {
    for (const ClosedLoopMode& m : s.equilibrium.modes) {
      if (!m.poorly_damped() || m.damping_ratio < 0.0 || !m.period) continue;  // a growing mode is the verdict's
      const auto same = std::find_if(found.begin(), found.end(), [&](const auto& f) {
        return f.first->eigenvalue == m.eigenvalue && f.first->motion == m.motion;
      });
      if (same != found.end()) {
        same->second.push_back(std::to_string(s.sequence));
      } else {
        found.push_back({&m, {setpoint_name(s)}});
      }
    }
  }
  std::vector<std::string> out;
  for (const auto& [m, where] : found) {
    out.push_back(fmt::format(
        "{}: a poorly damped mode, {}: damping ratio {:.3g} (below {}), period {:.3g} s, {}",
        where.size() == 1 ? where[0]
                          : fmt::format("{} and {}", fmt::join(where.begin(), where.end() - 1, ", "), where.back()),
        m->motion, m->damping_ratio, kPoorDampingRatio, *m->period, eigenvalue_text(m->eigenvalue)));
  }
  return out;
}

TimelineStability analyze_timeline(const Scenario& s, std::optional<std::uint32_t> only) {
  TimelineStability out;
  out.timeline_setpoints = s.setpoints.size();
  out.believed_differs = !(s.believed.parameters() == s.model.parameters());
  // The linearisation depends on a setpoint's pitch and normal force only (companion Remark 13).
  std::map<std::pair<double, double>, EquilibriumStability> analysed;
  for (const SetpointEvent& e : s.setpoints) {
    if (only && e.sequence != *only) continue;
    const std::pair key{e.setpoint.pitch, e.setpoint.normal_force};
    auto at = analysed.find(key);
    if (at == analysed.end()) {
      at =
          analysed
              .emplace(key, analyze_equilibrium(s.model, s.believed, s.control.vehicles, e.setpoint, s.analysis_lambda))
              .first;
    }
    EquilibriumStability equilibrium = at->second;
    equilibrium.setpoint = e.setpoint;
    out.setpoints.push_back({e.sequence, e.time, e.label, std::move(equilibrium)});
  }
  out.report = analyze_stability(s.believed, s.control.vehicles, s.analysis_lambda);
  out.conditions = check_conditions(s, out.report);
  out.conditions.push_back(tension_margin(out.setpoints));
  return out;
}

}  // namespace barsim
