#include "runtime/protocol/command_admission.hpp"

#include <fmt/format.h>

#include <cmath>

#include "runtime/protocol/topics.hpp"

namespace barsim::dds {
namespace {

bool finite(const Vector3& v) { return v.allFinite(); }

bool finite(const Measurement& m) {
  return finite(m.p_vehicle) && finite(m.v_vehicle) && finite(m.n) && std::isfinite(m.yaw_rate);
}

bool finite(const VehicleCommand& c) {
  return finite(c.u) && finite(c.thrust) && finite(c.r) && std::isfinite(c.xi) && finite(c.r_next) &&
         std::isfinite(c.xi_next) && finite(c.measured);
}

}  // namespace

CommandAdmission::CommandAdmission(const Model& model, ClockMode clock, double max_thrust_factor)
    : clock_(clock), max_thrust_factor_(max_thrust_factor) {
  for (int j = 0; j < kVehicles; ++j) {
    thrust_limit_[static_cast<size_t>(j)] = max_thrust_factor * (model.m_vehicle(j) + model.m()) * model.g();
  }
}

std::optional<std::string> CommandAdmission::reason_to_reject(const CommandSample& c, int topic_vehicle,
                                                              const VehicleRoster& roster, std::int64_t k,
                                                              std::optional<std::int64_t> newest) const {
  const int id = c.vehicle_id;
  if (id < 1 || id > kVehicles) return fmt::format("unknown vehicle id: {} (expected 1 or {})", id, kVehicles);
  if (id != topic_vehicle) {
    return fmt::format("on another vehicle's topic: vehicle {}'s command on {} (expected vehicle {}'s)", id,
                       command_topic(topic_vehicle).name, topic_vehicle);
  }
  if (!roster.owns(id, c.incarnation)) {
    return fmt::format("not from the assigned agent: vehicle {}'s command from incarnation {} ({})", id, c.incarnation,
                       roster.owner(id) ? "vehicle assigned to another agent" : "vehicle unassigned");
  }
  if (!finite(c.command)) return fmt::format("non-finite values: vehicle {}'s command for step {}", id, c.step);
  const double thrust = c.command.thrust.norm();
  const double limit = thrust_limit(static_cast<size_t>(id - 1));
  if (thrust > limit) {
    return fmt::format(
        "implausibly large thrust: vehicle {}'s |thrust| = {:.4g} N for step {} (limit {:.4g} N = {} (m_j + m) g)", id,
        thrust, c.step, limit, max_thrust_factor_);
  }
  // Lockstep: the answer to the current state only. Realtime: the newest
  // command wins, never one for a state the plant has not published yet.
  const bool wrong_step = clock_ == ClockMode::kLockstep ? c.step != k : (c.step > k || (newest && c.step <= *newest));
  if (wrong_step) {
    return fmt::format("wrong step: vehicle {}'s command for step {} while the plant is at step {}", id, c.step, k);
  }
  return std::nullopt;
}

}  // namespace barsim::dds
