// Every field of each message type, walked from barsim's own types
// (runtime/protocol/messages.hpp) and not from runtime/transport/message_fields.hpp's tables,
// for the tests that check the tables: MessageWalk<T>::each(value, f) calls
// f on every number, enumerator and string of value, in a fixed order (S is
// T or const T). A message type without a walk does not compile in them.
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "core/control/gains.hpp"
#include "core/sim/timeline.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::test {

template <typename S, typename F>
void each_coordinate(S& vector, F& f) {
  for (Eigen::Index k = 0; k < vector.size(); ++k) f(vector(k));
}

template <typename T>
struct MessageWalk;

template <>
struct MessageWalk<VehicleCommand> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    each_coordinate(v.u, f);
    each_coordinate(v.thrust, f);
    each_coordinate(v.r, f);
    f(v.xi);
    f(v.saturated);
    each_coordinate(v.r_next, f);
    f(v.xi_next);
    each_coordinate(v.measured.p_vehicle, f);
    each_coordinate(v.measured.v_vehicle, f);
    each_coordinate(v.measured.n, f);
    f(v.measured.yaw_rate);
  }
};

template <>
struct MessageWalk<dds::HeldCommand> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.step);
    f(v.age);
    MessageWalk<VehicleCommand>::each(v.command, f);
  }
};

template <>
struct MessageWalk<CableEvent> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.t);
    f(v.cable);
    f(v.kind);
    f(v.impulse);
    f(v.energy_lost);
    f(v.taut_after);
  }
};

template <>
struct MessageWalk<dds::PlantSample> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.step);
    f(v.t);
    each_coordinate(v.x.x, f);
    for (auto& tension : v.tension) f(tension);
    f(v.residual);
    f(v.lateness);
    for (auto& held : v.held) MessageWalk<dds::HeldCommand>::each(held, f);
    f(v.rejected_commands);
    f(v.flags);
    for (auto& taut : v.cables.taut) f(taut);
    for (auto& impulse : v.cables.impulse) f(impulse);
    for (auto& event : v.cables.events) MessageWalk<CableEvent>::each(event, f);
    f(v.cables.event_count);
  }
};

template <>
struct MessageWalk<dds::StateBatch> {
  /// A full batch, as many states as the wire holds (a batch of another
  /// size walks another number of fields).
  template <typename S, typename F>
  static void each(S& v, F& f) {
    if constexpr (!std::is_const_v<S>) v.states.resize(dds::StateBatch::kCapacity);
    for (auto& state : v.states) MessageWalk<dds::PlantSample>::each(state, f);
  }
};

template <>
struct MessageWalk<dds::CommandSample> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.vehicle_id);
    f(v.step);
    f(v.incarnation);
    MessageWalk<VehicleCommand>::each(v.command, f);
  }
};

template <>
struct MessageWalk<dds::MeasurementSample> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.vehicle_id);
    f(v.step);
    each_coordinate(v.measured.p_vehicle, f);
    each_coordinate(v.measured.v_vehicle, f);
    each_coordinate(v.measured.n, f);
    f(v.measured.yaw_rate);
  }
};

template <>
struct MessageWalk<SetpointEvent> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.sequence);
    f(v.time);
    each_coordinate(v.setpoint.p_W, f);
    f(v.setpoint.yaw);
    f(v.setpoint.pitch);
    f(v.setpoint.normal_force);
    f(v.label);
  }
};

template <>
struct MessageWalk<DisturbanceEvent> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.sequence);
    f(v.time);
    f(v.duration);
    f(v.target);
    each_coordinate(v.force, f);
    f(v.bar_offset);
    f(v.label);
  }
};

template <>
struct MessageWalk<dds::TimeGrant> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.horizon_step);
    f(v.horizon_time);
    f(v.setpoints_issued);
    f(v.disturbances_issued);
  }
};

template <>
struct MessageWalk<dds::Progress> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.step);
    f(v.t);
  }
};

template <>
struct MessageWalk<dds::Assignment> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.vehicle_id);
    f(v.incarnation);
    f(v.origin);
    f(v.epoch);
  }
};

template <>
struct MessageWalk<dds::Incident> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.step);
    f(v.t);
    f(v.kind);
    f(v.vehicle_id);
    f(v.latency);
    f(v.message);
    f(v.last_step);
  }
};

template <>
struct MessageWalk<dds::StatusMessage> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.role);
    f(v.id);
    f(v.incarnation);
    f(v.phase);
    f(v.step);
    f(v.origin);
    f(v.message);
  }
};

template <>
struct MessageWalk<dds::VehicleDescription> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.vehicle_id);
    f(v.mass);
    f(v.cable_length);
    f(v.attachment);
#define BARSIM_EACH_GAIN(name, unit, positive) f(v.gains.name);
    BARSIM_VEHICLE_GAINS(BARSIM_EACH_GAIN)
#undef BARSIM_EACH_GAIN
    f(v.bar_mass_estimate);
    f(v.mass_estimate);
    for (auto& sigma : v.saturation) f(sigma);
    each_coordinate(v.hover_thrust, f);
    f(v.origin);
  }
};

template <>
struct MessageWalk<dds::Recorded> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.incarnation);
    f(v.rows);
  }
};

template <>
struct MessageWalk<dds::EventReport> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.role);
    f(v.id);
    f(v.origin);
    f(v.kind);
    f(v.sequence_number);
    f(v.applied);
    f(v.step);
    f(v.reason);
  }
};

template <>
struct MessageWalk<dds::RunAnnouncement> {
  template <typename S, typename F>
  static void each(S& v, F& f) {
    f(v.run_id);
    f(v.incarnation);
    f(v.announced_ns);
    f(v.scenario_digest);
    f(v.supervisor);
    f(v.scenario);
    f(v.clock);
    f(v.control_period);
    f(v.last_step);
    f(v.setpoints_total);
    f(v.disturbances_total);
    f(v.recorder);
    f(v.seed);
  }
};

}  // namespace barsim::test
