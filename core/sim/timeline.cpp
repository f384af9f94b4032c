#include "core/sim/timeline.hpp"

#include <algorithm>
#include <cmath>

namespace barsim {

std::int64_t first_step_at(double t, double h) {
  return static_cast<std::int64_t>(std::ceil(t / h - 1e-9));
}

void SetpointSchedule::add(const SetpointEvent& event) {
  const auto later = [](const SetpointEvent& a, const SetpointEvent& b) {
    return a.time != b.time ? a.time < b.time : a.sequence < b.sequence;
  };
  pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), event, later), event);
}

std::optional<SetpointEvent> SetpointSchedule::due(std::int64_t k, double h) {
  std::optional<SetpointEvent> out;
  auto it = pending_.begin();
  while (it != pending_.end() && first_step_at(it->time, h) <= k) out = *it++;
  pending_.erase(pending_.begin(), it);
  return out;
}

void DisturbanceSchedule::add(const DisturbanceEvent& event) { events_.push_back(event); }

Loads DisturbanceSchedule::over_step(std::int64_t k, double h, const Vector3& n) const {
  Loads loads;
  const double t0 = static_cast<double>(k) * h;
  const double t1 = static_cast<double>(k + 1) * h;
  for (const DisturbanceEvent& e : events_) {
    const double overlap = std::min(t1, e.time + e.duration) - std::max(t0, e.time);
    if (overlap <= 0.0) continue;
    const Vector3 force = e.force * (overlap / h);
    switch (e.target) {
      case DisturbanceTarget::kBar:
        loads.bar_force += force;
        loads.bar_torque += e.bar_offset * cross<double>(n, force);
        break;
      case DisturbanceTarget::kVehicle1: loads.vehicle_force[0] += force; break;
      case DisturbanceTarget::kVehicle2: loads.vehicle_force[1] += force; break;
    }
  }
  return loads;
}

void DisturbanceSchedule::forget_before(double t) {
  std::erase_if(events_, [t](const DisturbanceEvent& e) { return e.time + e.duration < t; });
}

}  // namespace barsim

namespace barsim {

Loads with_thrust(Loads disturbance, const std::array<Vector3, 2>& thrust) {
  for (int i = 0; i < 2; ++i) disturbance.vehicle_force[i] += thrust[i];
  return disturbance;
}

}  // namespace barsim
