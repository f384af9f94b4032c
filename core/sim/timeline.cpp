// The scenario's events (setpoints, force pulses) mapped onto sample steps,
// each pulse weighted by its overlap with a step: no equation.

#include "core/sim/timeline.hpp"

#include <algorithm>
#include <cmath>

namespace barsim {
namespace {

/// How long the pulse acts within step k [s] (0 or less: not at all).
double overlap(const DisturbanceEvent& e, std::int64_t k, double h) {
  const double t0 = static_cast<double>(k) * h;
  const double t1 = static_cast<double>(k + 1) * h;
  return std::min(t1, e.time + e.duration) - std::max(t0, e.time);
}

}  // namespace

std::int64_t first_step_at(double t, double h) { return static_cast<std::int64_t>(std::ceil(t / h - 1e-9)); }

std::uint32_t setpoints_due(const std::vector<SetpointEvent>& setpoints, std::int64_t k, double h) {
  return static_cast<std::uint32_t>(std::count_if(
      setpoints.begin(), setpoints.end(), [&](const SetpointEvent& e) { return first_step_at(e.time, h) <= k; }));
}

std::uint32_t disturbances_due(const std::vector<DisturbanceEvent>& disturbances, std::int64_t k, double h) {
  return static_cast<std::uint32_t>(
      std::count_if(disturbances.begin(), disturbances.end(),
                    [&](const DisturbanceEvent& e) { return first_step_acting(e, h) <= k; }));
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

std::int64_t first_step_acting(const DisturbanceEvent& e, double h) {
  const std::int64_t k = first_step_at(e.time, h);
  return k > 0 && overlap(e, k - 1, h) > 0.0 ? k - 1 : k;
}

void DisturbanceSchedule::add(const DisturbanceEvent& event) {
  events_.push_back(event);
  started_.push_back(false);
}

std::vector<std::uint32_t> DisturbanceSchedule::starting(std::int64_t k, double h) {
  std::vector<std::uint32_t> out;
  for (size_t i = 0; i < events_.size(); ++i) {
    if (started_[i] || overlap(events_[i], k, h) <= 0.0) continue;
    started_[i] = true;
    out.push_back(events_[i].sequence);
  }
  return out;
}

Loads DisturbanceSchedule::over_step(std::int64_t k, double h, const Vector3& n) const {
  Loads loads;
  for (const DisturbanceEvent& e : events_) {
    const double acting = overlap(e, k, h);
    if (acting <= 0.0) continue;
    const Vector3 force = e.force * (acting / h);
    switch (e.target) {
      case DisturbanceTarget::kBar:
        loads.bar_force += force;
        loads.bar_torque += e.bar_offset * cross<double>(n, force);
        break;
      case DisturbanceTarget::kVehicle1:
        loads.vehicle_force[0] += force;
        break;
      case DisturbanceTarget::kVehicle2:
        loads.vehicle_force[1] += force;
        break;
    }
  }
  return loads;
}

}  // namespace barsim

namespace barsim {

Loads with_thrust(Loads disturbance, const std::array<Vector3, kVehicles>& thrust) {
  for (int i = 0; i < kVehicles; ++i) disturbance.vehicle_force[i] += thrust[i];
  return disturbance;
}

}  // namespace barsim
