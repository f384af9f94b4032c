// The limits on a run's events, shared by the parser and the processes: no
// equation.

#include "core/sim/event_limits.hpp"

#include <fmt/format.h>
#include <cmath>

#include "core/model/units.hpp"

namespace barsim {
namespace {

std::optional<EventProblem> time_problem(double time, double run_end) {
  if (!std::isfinite(time)) return EventProblem{"time", "non-finite values", "finite numbers"};
  if (time < 0.0 || time > run_end) {
    return EventProblem{"time", fmt::format("time {:.6g} s", time),
                        fmt::format("a time within the run, 0 to {:.6g} s", run_end)};
  }
  return std::nullopt;
}

std::string text(const Vector3& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v(0), v(1), v(2)); }

}  // namespace

std::optional<EventProblem> setpoint_problem(const SetpointEvent& e, double run_end) {
  const Vector3& p = e.setpoint.p_W;
  if (!p.allFinite() || !std::isfinite(e.setpoint.yaw) || !std::isfinite(e.setpoint.pitch) || !std::isfinite(e.time)) {
    return EventProblem{"position", "non-finite values", "finite numbers"};
  }
  if (!std::isfinite(e.setpoint.normal_force) || std::abs(e.setpoint.normal_force) > kMaxDisturbanceForce) {
    return EventProblem{"normal_force", fmt::format("normal force {:.4g} N", e.setpoint.normal_force),
                        fmt::format("a finite normal force of at most {:.0e} N", kMaxDisturbanceForce)};
  }
  if (p.stableNorm() > kMaxSetpointDistance) {
    return EventProblem{"position", fmt::format("position {:.4g} m from the origin", p.stableNorm()),
                        fmt::format("within {} m", kMaxSetpointDistance)};
  }
  const double max_pitch = kMaxSetpointPitchDeg / kDegreesPerRadian;
  if (std::abs(e.setpoint.pitch) > max_pitch) {
    return EventProblem{"pitch_deg", fmt::format("pitch {:.4g} rad", e.setpoint.pitch),
                        fmt::format("|pitch| <= {:.4g} rad, {} deg", max_pitch, kMaxSetpointPitchDeg)};
  }
  return time_problem(e.time, run_end);
}

std::optional<EventProblem> disturbance_problem(const DisturbanceEvent& e, double run_end) {
  if (!e.force.allFinite() || !std::isfinite(e.duration) || !std::isfinite(e.bar_offset) || !std::isfinite(e.time)) {
    return EventProblem{"force", "non-finite values", "finite numbers"};
  }
  if (!(e.duration > 0.0)) {
    return EventProblem{"duration", fmt::format("duration {:.6g} s", e.duration), "a duration > 0"};
  }
  if (e.force.stableNorm() > kMaxDisturbanceForce) {
    return EventProblem{"force", fmt::format("|force| {:.4g} N", e.force.stableNorm()),
                        fmt::format("at most {:.0e} N", kMaxDisturbanceForce)};
  }
  if (std::abs(e.bar_offset) > kMaxBarOffset) {
    return EventProblem{"bar_offset", fmt::format("bar_offset {:.4g} m", e.bar_offset),
                        fmt::format("|bar_offset| <= {} m", kMaxBarOffset)};
  }
  return time_problem(e.time, run_end);
}

std::optional<std::string> difference(const SetpointEvent& r, const SetpointEvent& x) {
  if (r.time != x.time) return fmt::format("time {} s instead of {} s", r.time, x.time);
  if (r.setpoint.p_W != x.setpoint.p_W) {
    return fmt::format("position {} instead of {}", text(r.setpoint.p_W), text(x.setpoint.p_W));
  }
  if (r.setpoint.yaw != x.setpoint.yaw || r.setpoint.pitch != x.setpoint.pitch) {
    return fmt::format("yaw {:.6g} deg, pitch {:.6g} deg instead of {:.6g} deg, {:.6g} deg",
                       r.setpoint.yaw * kDegreesPerRadian, r.setpoint.pitch * kDegreesPerRadian,
                       x.setpoint.yaw * kDegreesPerRadian, x.setpoint.pitch * kDegreesPerRadian);
  }
  if (r.setpoint.normal_force != x.setpoint.normal_force) {
    return fmt::format("normal force {:.6g} N instead of {:.6g} N", r.setpoint.normal_force, x.setpoint.normal_force);
  }
  return std::nullopt;
}

std::optional<std::string> difference(const DisturbanceEvent& r, const DisturbanceEvent& x) {
  if (r.time != x.time) return fmt::format("time {} s instead of {} s", r.time, x.time);
  if (r.duration != x.duration) return fmt::format("duration {} s instead of {} s", r.duration, x.duration);
  if (r.target != x.target) {
    return fmt::format("target {} instead of {}", static_cast<int>(r.target), static_cast<int>(x.target));
  }
  if (r.force != x.force) return fmt::format("force {} instead of {}", text(r.force), text(x.force));
  if (r.bar_offset != x.bar_offset) return fmt::format("bar_offset {} m instead of {} m", r.bar_offset, x.bar_offset);
  return std::nullopt;
}

}  // namespace barsim
