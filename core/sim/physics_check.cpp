// When the model stops describing the world: with rigid cables a slack cable
// (a tension at or below zero), with hybrid ones cables that chatter, and a
// state that is not finite or has run away: no equation (the tensions it
// reads are those of companion eq. 13, from core/model).

#include "core/sim/physics_check.hpp"

#include <fmt/format.h>
#include <cmath>

namespace barsim {

std::optional<PhysicsFault> check_physics(const MechanicalState& x, const StepDiagnostics& step, double t,
                                          const DivergenceLimits& limits) {
  for (int i = 0; i < kVehicles; ++i) {
    const double tension = step.min_tension[i];
    if (!std::isfinite(tension)) {
      return PhysicsFault{t, fmt::format("T{}", i + 1), tension,
                          fmt::format("cable {}'s tension became non-finite in the step to t = {:.3f} s", i + 1, t)};
    }
    if (step.slack_is_fault && tension <= 0.0) {
      return PhysicsFault{t, fmt::format("T{}", i + 1), tension,
                          fmt::format("cable {} went slack in the step to t = {:.3f} s (tension {:.4g} N): the "
                                      "rigid-cable model no longer holds",
                                      i + 1, t, tension)};
    }
  }
  if (step.cables_chatter) {
    return PhysicsFault{t, "cable events", static_cast<double>(step.cables.event_count),
                        fmt::format("the cables chatter: more than {} slack and snap events in the step to t = {:.3f} "
                                    "s (lower [cables] restitution, or raise min_rebound_speed)",
                                    kMaxCableEvents, t)};
  }
  if (!x.x.allFinite()) {
    return PhysicsFault{t, "state", std::numeric_limits<double>::quiet_NaN(),
                        fmt::format("the state became non-finite at t = {:.3f} s", t)};
  }
  const auto check = [&](const std::string& name, double value, double bound, const char* unit) {
    return value > bound ? std::optional<PhysicsFault>(PhysicsFault{
                               t, name, value,
                               fmt::format("the state diverged at t = {:.3f} s: {} = {:.4g} {} (bound {} {})", t, name,
                                           value, unit, bound, unit)})
                         : std::nullopt;
  };
  for (auto fault :
       {check("|p|", x.p().norm(), limits.position, "m"), check("|p1|", x.p_vehicle(0).norm(), limits.position, "m"),
        check("|p2|", x.p_vehicle(1).norm(), limits.position, "m"), check("|v|", x.v().norm(), limits.speed, "m/s"),
        check("|v1|", x.v_vehicle(0).norm(), limits.speed, "m/s"),
        check("|v2|", x.v_vehicle(1).norm(), limits.speed, "m/s"), check("|w|", x.w().norm(), limits.rate, "rad/s")}) {
    if (fault) return fault;
  }
  return std::nullopt;
}

}  // namespace barsim
