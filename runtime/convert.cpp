#include "runtime/convert.hpp"

#include "core/model/equilibrium.hpp"

namespace barsim::dds {

static_assert(barsim_msg_VEHICLES == kVehicles, "idl/barsim.idl's VEHICLES is barsim::kVehicles");

barsim_msg_Vec3 to_msg(const Vector3& v) { return barsim_msg_Vec3{v(0), v(1), v(2)}; }
Vector3 from_msg(const barsim_msg_Vec3& v) { return Vector3(v.x, v.y, v.z); }

barsim_msg_Command to_msg(const VehicleCommand& c) {
  return barsim_msg_Command{to_msg(c.u), to_msg(c.thrust), to_msg(c.r), c.xi, c.saturated, to_msg(c.r_next), c.xi_next};
}

VehicleCommand from_msg(const barsim_msg_Command& m) {
  VehicleCommand c;
  c.u = from_msg(m.u);
  c.thrust = from_msg(m.thrust);
  c.r = from_msg(m.r);
  c.xi = m.xi;
  c.saturated = m.saturated;
  c.r_next = from_msg(m.r_next);
  c.xi_next = m.xi_next;
  return c;
}

barsim_msg_HeldCommand to_msg(const HeldCommand& h) { return barsim_msg_HeldCommand{h.step, h.age, to_msg(h.command)}; }

HeldCommand from_msg(const barsim_msg_HeldCommand& m) { return HeldCommand{m.step, m.age, from_msg(m.command)}; }

barsim_msg_SystemState to_msg(const PlantSample& s) {
  barsim_msg_SystemState m{};
  m.step = s.step;
  m.t = s.t;
  m.p = to_msg(s.x.p());
  m.n = to_msg(s.x.n());
  m.v = to_msg(s.x.v());
  m.w = to_msg(s.x.w());
  for (int i = 0; i < kVehicles; ++i) {
    m.p_vehicle[i] = to_msg(s.x.p_vehicle(i));
    m.v_vehicle[i] = to_msg(s.x.v_vehicle(i));
    m.tension[i] = s.tension[i];
    m.held[i] = to_msg(s.held[i]);
  }
  m.residual = s.residual;
  m.rejected_commands = s.rejected_commands;
  m.flags = s.flags;
  return m;
}

PlantSample from_msg(const barsim_msg_SystemState& m) {
  PlantSample s;
  s.step = m.step;
  s.t = m.t;
  s.x.p() = from_msg(m.p);
  s.x.n() = from_msg(m.n);
  s.x.v() = from_msg(m.v);
  s.x.w() = from_msg(m.w);
  for (int i = 0; i < kVehicles; ++i) {
    s.x.p_vehicle(i) = from_msg(m.p_vehicle[i]);
    s.x.v_vehicle(i) = from_msg(m.v_vehicle[i]);
    s.tension[i] = m.tension[i];
    s.held[i] = from_msg(m.held[i]);
  }
  s.residual = m.residual;
  s.rejected_commands = m.rejected_commands;
  s.flags = m.flags;
  return s;
}

barsim_msg_VehicleCommand to_msg(const CommandSample& c) {
  return barsim_msg_VehicleCommand{c.vehicle_id, c.step, c.incarnation, to_msg(c.command)};
}

CommandSample from_msg(const barsim_msg_VehicleCommand& m) {
  return CommandSample{m.vehicle_id, m.step, m.incarnation, from_msg(m.command)};
}

barsim_msg_Setpoint to_msg(const SetpointEvent& e) {
  return barsim_msg_Setpoint{e.sequence,     e.time,           to_msg(e.setpoint.p_W),
                             e.setpoint.yaw, e.setpoint.pitch, const_cast<char*>(e.label.c_str())};
}

SetpointEvent from_msg(const barsim_msg_Setpoint& m) {
  return SetpointEvent{m.sequence_number, m.effective_time, PoseSetpoint{from_msg(m.position), m.yaw, m.pitch},
                       m.label};
}

barsim_msg_Disturbance to_msg(const DisturbanceEvent& e) {
  return barsim_msg_Disturbance{e.sequence,
                                e.time,
                                e.duration,
                                static_cast<int32_t>(e.target),
                                to_msg(e.force),
                                e.bar_offset,
                                const_cast<char*>(e.label.c_str())};
}

DisturbanceEvent from_msg(const barsim_msg_Disturbance& m) {
  return DisturbanceEvent{m.sequence_number, m.effective_time, m.duration, static_cast<DisturbanceTarget>(m.target),
                          from_msg(m.force), m.bar_offset,     m.label};
}

StepRecord step_record(const PlantSample& state, const PlantSample& next) {
  return StepRecord{state.step,    state.t,       state.x, {next.held[0].command, next.held[1].command},
                    state.tension, state.residual};
}

StatusMessage from_msg(const barsim_msg_Status& m) {
  return StatusMessage{static_cast<Role>(m.role),
                       m.id,
                       m.incarnation,
                       static_cast<Phase>(m.phase),
                       m.step,
                       m.origin != nullptr ? m.origin : "",
                       m.message != nullptr ? m.message : ""};
}

barsim_msg_Status to_msg(const StatusMessage& s) {
  return barsim_msg_Status{static_cast<std::int32_t>(s.role),   s.id,   s.incarnation,
                           static_cast<std::int32_t>(s.phase),  s.step, const_cast<char*>(s.origin.c_str()),
                           const_cast<char*>(s.message.c_str())};
}

SampleInfo info_of(const dds_sample_info_t& info) {
  return SampleInfo{info.valid_data, info.instance_state == DDS_IST_ALIVE, info.source_timestamp};
}

TimeGrant from_msg(const barsim_msg_TimeGrant& m) {
  return TimeGrant{m.horizon_step, m.horizon_time, m.setpoints_issued, m.disturbances_issued};
}

barsim_msg_TimeGrant to_msg(const TimeGrant& g) {
  return barsim_msg_TimeGrant{g.horizon_step, g.horizon_time, g.setpoints_issued, g.disturbances_issued};
}

RunAnnouncement from_msg(const barsim_msg_RunInfo& m) {
  return RunAnnouncement{m.run_id,    m.supervisor,      m.scenario,           m.clock,   m.control_period,
                         m.last_step, m.setpoints_total, m.disturbances_total, m.recorder};
}

barsim_msg_RunInfo to_msg(const RunAnnouncement& a) {
  barsim_msg_RunInfo m{};
  m.run_id = const_cast<char*>(a.run_id.c_str());
  m.supervisor = const_cast<char*>(a.supervisor.c_str());
  m.scenario = const_cast<char*>(a.scenario.c_str());
  m.clock = a.clock;
  m.control_period = a.control_period;
  m.last_step = a.last_step;
  m.setpoints_total = a.setpoints_total;
  m.disturbances_total = a.disturbances_total;
  m.recorder = a.recorder;
  return m;
}

VehicleLaw law_of(const barsim_msg_VehicleDescription& m, const ControllerParameters& scenario) {
  bool same = m.bar_mass_estimate == scenario.bar_mass_estimate && m.mass_estimate == scenario.vehicle_mass_estimate;
#define BARSIM_SAME_GAIN(name, unit, positive) same = same && m.name == scenario.gains.name;
  BARSIM_VEHICLE_GAINS(BARSIM_SAME_GAIN)
#undef BARSIM_SAME_GAIN
  return same ? VehicleLaw::kBarsim : VehicleLaw::kOwn;
}

barsim_msg_VehicleDescription vehicle_description(const Model& model, int index, const ControllerParameters& c,
                                                  const std::string& origin) {
  barsim_msg_VehicleDescription m{};
  m.vehicle_id = index + 1;
  m.mass = model.m_vehicle(index);
  m.cable_length = model.l(index);
  m.attachment = model.d(index);
  // The IDL names each gain as the scenario does (core/control/gains.hpp).
#define BARSIM_COPY_GAIN(name, unit, positive) m.name = c.gains.name;
  BARSIM_VEHICLE_GAINS(BARSIM_COPY_GAIN)
#undef BARSIM_COPY_GAIN
  m.bar_mass_estimate = c.bar_mass_estimate;
  m.mass_estimate = c.vehicle_mass_estimate;
  static_assert(std::size(decltype(m.saturation){}) == kSaturationChannels.size());
  for (size_t ch = 0; ch < kSaturationChannels.size(); ++ch)
    m.saturation[ch] = c.saturation.*kSaturationChannels[ch].member;
  m.hover_thrust = to_msg(equilibrium_input(model, index));  // companion eq. 24
  m.origin = const_cast<char*>(origin.c_str());
  return m;
}

}  // namespace barsim::dds
