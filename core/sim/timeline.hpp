// Scheduled events (setpoint changes, disturbance force pulses) and how they
// map onto sample steps. The in-process simulation and the distributed nodes
// use these same schedules, so an event takes effect at the same step in both.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model/dynamics.hpp"
#include "core/model/equilibrium.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

/// First step k with k h >= t; a time within 1e-9 h of a step counts as that step.
std::int64_t first_step_at(double t, double h);

struct SetpointEvent {
  std::uint32_t sequence = 0;
  double time = 0.0;  ///< effective sim time [s]
  PoseSetpoint setpoint;
  std::string label;  ///< for people: progress display, plots, summary
};

enum class DisturbanceTarget { kBar = 0, kVehicle1 = 1, kVehicle2 = 2 };

/// A constant force on one body over [time, time + duration).
struct DisturbanceEvent {
  std::uint32_t sequence = 0;
  double time = 0.0;      ///< start [s]
  double duration = 0.0;  ///< [s]
  DisturbanceTarget target = DisturbanceTarget::kBar;
  Vector3 force = Vector3::Zero();  ///< [N], world frame
  double bar_offset = 0.0;          ///< where on the bar it acts, along n from the centre [m] (bar only)
  std::string label;
  Vector3 impulse() const { return force * duration; }
};

/// How many of a run's setpoints (sorted by time) are effective by step k:
/// the ones an agent needs to answer state k.
std::uint32_t setpoints_due(const std::vector<SetpointEvent>& setpoints, std::int64_t k, double h);
/// How many of a run's disturbances (sorted by time) start acting by step k:
/// the ones the plant needs to integrate step k.
std::uint32_t disturbances_due(const std::vector<DisturbanceEvent>& disturbances, std::int64_t k, double h);

/// The first step a pulse acts in (over_step() applies part of it there).
std::int64_t first_step_acting(const DisturbanceEvent& e, double h);

/// Setpoints ordered by effective time; due() hands each out once, at its step.
class SetpointSchedule {
 public:
  void add(const SetpointEvent& event);
  /// The newest setpoint that became effective at or before step k and has not
  /// been handed out, if any.
  std::optional<SetpointEvent> due(std::int64_t k, double h);
  bool empty() const { return pending_.empty(); }

 private:
  std::vector<SetpointEvent> pending_;  // sorted by time, then sequence
};

/// Disturbance pulses; over_step() gives the force held over one step.
class DisturbanceSchedule {
 public:
  void add(const DisturbanceEvent& event);
  /// The loads held over [k h, (k+1) h]: each pulse's force times the fraction
  /// of the step it overlaps, so the impulse is exact for any step size. A
  /// bar pulse off the centre adds the torque bar_offset n x F (n at t_k).
  Loads over_step(std::int64_t k, double h, const Vector3& n) const;
  /// The numbers of the pulses that start acting in step k (the first step
  /// they overlap), each handed out once: when the plant applied them.
  std::vector<std::uint32_t> starting(std::int64_t k, double h);
  const std::vector<DisturbanceEvent>& events() const { return events_; }

 private:
  std::vector<DisturbanceEvent> events_;
  std::vector<bool> started_;  ///< [index in events_]
};

}  // namespace barsim

namespace barsim {

/// The loads the plant holds over a step: the disturbances plus each
/// vehicle's thrust (added in this order everywhere, so that the in-process
/// and distributed runs produce the same bits).
Loads with_thrust(Loads disturbance, const std::array<Vector3, kVehicles>& thrust);

}  // namespace barsim
