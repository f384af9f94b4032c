#include "runtime/convert.hpp"

namespace barsim::dds {

barsim_msg_Vec3 to_msg(const Vector3& v) { return barsim_msg_Vec3{v(0), v(1), v(2)}; }
Vector3 from_msg(const barsim_msg_Vec3& v) { return Vector3(v.x, v.y, v.z); }

barsim_msg_HeldCommand to_msg(const HeldCommand& h) {
  return barsim_msg_HeldCommand{h.step,        h.age,         to_msg(h.command.u),
                                to_msg(h.command.thrust), to_msg(h.command.r), h.command.xi,
                                h.command.saturated, to_msg(h.command.r_next), h.command.xi_next};
}

HeldCommand from_msg(const barsim_msg_HeldCommand& m) {
  HeldCommand h;
  h.step = m.step;
  h.age = m.age;
  h.command.u = from_msg(m.u);
  h.command.thrust = from_msg(m.thrust);
  h.command.r = from_msg(m.r);
  h.command.xi = m.xi;
  h.command.saturated = m.saturated;
  h.command.r_next = from_msg(m.r_next);
  h.command.xi_next = m.xi_next;
  return h;
}

barsim_msg_SystemState to_msg(const PlantSample& s) {
  barsim_msg_SystemState m{};
  m.step = s.step;
  m.t = s.t;
  m.p = to_msg(s.x.p());
  m.n = to_msg(s.x.n());
  m.v = to_msg(s.x.v());
  m.w = to_msg(s.x.w());
  for (int i = 0; i < 2; ++i) {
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
  for (int i = 0; i < 2; ++i) {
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
  barsim_msg_VehicleCommand m{};
  m.vehicle_id = c.vehicle_id;
  m.step = c.step;
  m.u = to_msg(c.command.u);
  m.thrust = to_msg(c.command.thrust);
  m.r = to_msg(c.command.r);
  m.xi = c.command.xi;
  m.saturated = c.command.saturated;
  m.incarnation = c.incarnation;
  m.r_next = to_msg(c.command.r_next);
  m.xi_next = c.command.xi_next;
  return m;
}

CommandSample from_msg(const barsim_msg_VehicleCommand& m) {
  CommandSample c;
  c.vehicle_id = m.vehicle_id;
  c.step = m.step;
  c.incarnation = m.incarnation;
  c.command.u = from_msg(m.u);
  c.command.thrust = from_msg(m.thrust);
  c.command.r = from_msg(m.r);
  c.command.xi = m.xi;
  c.command.saturated = m.saturated;
  c.command.r_next = from_msg(m.r_next);
  c.command.xi_next = m.xi_next;
  return c;
}

barsim_msg_Setpoint to_msg(const SetpointEvent& e) {
  return barsim_msg_Setpoint{e.sequence,         e.time, to_msg(e.setpoint.p_W), e.setpoint.yaw, e.setpoint.pitch,
                             const_cast<char*>(e.label.c_str())};
}

SetpointEvent from_msg(const barsim_msg_Setpoint& m) {
  return SetpointEvent{m.sequence_number, m.effective_time, PoseSetpoint{from_msg(m.position), m.yaw, m.pitch},
                       m.label};
}

barsim_msg_Disturbance to_msg(const DisturbanceEvent& e) {
  return barsim_msg_Disturbance{e.sequence,   e.time,     e.duration, static_cast<int32_t>(e.target),
                                to_msg(e.force), e.bar_offset, const_cast<char*>(e.label.c_str())};
}

DisturbanceEvent from_msg(const barsim_msg_Disturbance& m) {
  return DisturbanceEvent{m.sequence_number, m.effective_time, m.duration, static_cast<DisturbanceTarget>(m.target),
                          from_msg(m.force), m.bar_offset, m.label};
}

StepRecord step_record(const PlantSample& state, const PlantSample& next) {
  return StepRecord{state.step, state.t, state.x, {next.held[0].command, next.held[1].command}, state.tension,
                    state.residual};
}

RunAnnouncement from_msg(const barsim_msg_RunInfo& m) {
  return RunAnnouncement{m.run_id,    m.supervisor,      m.scenario,           m.clock, m.control_period,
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

barsim_msg_VehicleDescription vehicle_description(const Model& model, int index, const ControllerParameters& c,
                                                  const std::string& origin) {
  const VehicleGains& k = c.gains;
  const SaturationLimits& s = c.saturation;
  barsim_msg_VehicleDescription m{};
  m.vehicle_id = index + 1;
  m.mass = model.m_vehicle(index);
  m.cable_length = model.l(index);
  m.attachment = model.d(index);
  m.kp_x = k.kp_x;
  m.kd_x = k.kd_x;
  m.kp_y = k.kp_y;
  m.kd_y = k.kd_y;
  m.kp_psi = k.kp_psi;
  m.kd_psi = k.kd_psi;
  m.kp_z = k.kp_z;
  m.kd_z = k.kd_z;
  m.ki_z = k.ki_z;
  m.k_r = k.k_r;
  m.bar_mass_estimate = c.bar_mass_estimate;
  m.mass_estimate = c.vehicle_mass_estimate;
  const double sigmas[8] = {s.position_x, s.velocity_x, s.position_y, s.velocity_y,
                            s.position_z, s.velocity_z, s.yaw_rate, s.integral};
  for (int ch = 0; ch < 8; ++ch) m.saturation[ch] = sigmas[ch];
  m.origin = const_cast<char*>(origin.c_str());
  return m;
}

}  // namespace barsim::dds
