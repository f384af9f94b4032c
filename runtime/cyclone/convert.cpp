#include "runtime/cyclone/convert.hpp"

#include <cstddef>
#include <iterator>
#include <string>
#include <tuple>

namespace barsim::dds::cyclone {

static_assert(barsim_msg_VEHICLES == kVehicles, "idl/barsim.idl's VEHICLES is barsim::kVehicles");
static_assert(std::size(barsim_msg_SystemState{}.tension) == kVehicles &&
                  std::size(barsim_msg_SystemState{}.held) == kVehicles &&
                  std::size(barsim_msg_SystemState{}.p_vehicle) == kVehicles &&
                  std::size(barsim_msg_SystemState{}.v_vehicle) == kVehicles,
              "SystemState's arrays have VEHICLES elements");
static_assert(barsim_msg_STATE_FINAL == kStateFinal && barsim_msg_STATE_SLACK == kStateSlack &&
              barsim_msg_STATE_EPILOGUE == kStateEpilogue && barsim_msg_STATE_FAULT == kStateFault);
static_assert(barsim_msg_TRAJECTORY_BATCH == StateBatch::kCapacity);
static_assert(barsim_msg_ROLE_PLANT == static_cast<int>(Role::kPlant) &&
              barsim_msg_ROLE_AGENT == static_cast<int>(Role::kAgent) &&
              barsim_msg_ROLE_SUPERVISOR == static_cast<int>(Role::kSupervisor) &&
              barsim_msg_ROLE_RECORDER == static_cast<int>(Role::kRecorder) &&
              barsim_msg_ROLE_LAUNCHER == static_cast<int>(Role::kLauncher));
static_assert(barsim_msg_PHASE_STARTING == static_cast<int>(Phase::kStarting) &&
              barsim_msg_PHASE_READY == static_cast<int>(Phase::kReady) &&
              barsim_msg_PHASE_RUNNING == static_cast<int>(Phase::kRunning) &&
              barsim_msg_PHASE_FAILED == static_cast<int>(Phase::kFailed) &&
              barsim_msg_PHASE_DONE == static_cast<int>(Phase::kDone) &&
              barsim_msg_PHASE_STOPPED == static_cast<int>(Phase::kStopped) &&
              barsim_msg_PHASE_INTERRUPTED == static_cast<int>(Phase::kInterrupted) &&
              barsim_msg_PHASE_PAUSED == static_cast<int>(Phase::kPaused));
static_assert(barsim_msg_INCIDENT_FAULT == static_cast<int>(IncidentKind::kFault) &&
              barsim_msg_INCIDENT_LOST == static_cast<int>(IncidentKind::kLost) &&
              barsim_msg_INCIDENT_REJOINED == static_cast<int>(IncidentKind::kRejoined) &&
              barsim_msg_INCIDENT_REFUSED == static_cast<int>(IncidentKind::kRefused) &&
              barsim_msg_INCIDENT_ROWS_LOST == static_cast<int>(IncidentKind::kRowsLost));
static_assert(barsim_msg_REPORT_SETPOINT == static_cast<int>(ReportKind::kSetpoint) &&
              barsim_msg_REPORT_DISTURBANCE == static_cast<int>(ReportKind::kDisturbance) &&
              barsim_msg_REPORT_COMMAND == static_cast<int>(ReportKind::kCommand));
static_assert(barsim_msg_TARGET_BAR == static_cast<int>(DisturbanceTarget::kBar) &&
              barsim_msg_TARGET_VEHICLE1 == static_cast<int>(DisturbanceTarget::kVehicle1) &&
              barsim_msg_TARGET_VEHICLE2 == static_cast<int>(DisturbanceTarget::kVehicle2));

namespace {

/// The C API's strings are not const; Cyclone only reads what is written.
char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string text(const char* s) { return s != nullptr ? s : ""; }

}  // namespace

barsim_msg_Vec3 to_msg(const Vector3& v) { return barsim_msg_Vec3{v(0), v(1), v(2)}; }
Vector3 from_msg(const barsim_msg_Vec3& v) { return Vector3(v.x, v.y, v.z); }

barsim_msg_AgentCommand to_msg(const VehicleCommand& c) {
  return barsim_msg_AgentCommand{to_msg(c.u), to_msg(c.thrust), to_msg(c.r), c.xi,
                                 c.saturated, to_msg(c.r_next), c.xi_next};
}

VehicleCommand from_msg(const barsim_msg_AgentCommand& m) {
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
  m.lateness = s.lateness;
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
  s.lateness = m.lateness;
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
                             e.setpoint.yaw, e.setpoint.pitch, e.setpoint.normal_force,
                             c_str(e.label)};
}

SetpointEvent from_msg(const barsim_msg_Setpoint& m) {
  return SetpointEvent{m.sequence_number, m.effective_time,
                       PoseSetpoint{from_msg(m.position), m.yaw, m.pitch, m.normal_force}, text(m.label)};
}

barsim_msg_Disturbance to_msg(const DisturbanceEvent& e) {
  return barsim_msg_Disturbance{e.sequence,      e.time,       e.duration,    static_cast<int32_t>(e.target),
                                to_msg(e.force), e.bar_offset, c_str(e.label)};
}

DisturbanceEvent from_msg(const barsim_msg_Disturbance& m) {
  return DisturbanceEvent{m.sequence_number, m.effective_time, m.duration,   static_cast<DisturbanceTarget>(m.target),
                          from_msg(m.force), m.bar_offset,     text(m.label)};
}

StatusMessage from_msg(const barsim_msg_Status& m) {
  return StatusMessage{static_cast<Role>(m.role),
                       m.id,
                       m.incarnation,
                       static_cast<Phase>(m.phase),
                       m.step,
                       text(m.origin),
                       text(m.message)};
}

barsim_msg_Status to_msg(const StatusMessage& s) {
  return barsim_msg_Status{static_cast<std::int32_t>(s.role),
                           s.id,
                           s.incarnation,
                           static_cast<std::int32_t>(s.phase),
                           s.step,
                           c_str(s.origin),
                           c_str(s.message)};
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
  return RunAnnouncement{text(m.run_id),
                         m.incarnation,
                         m.announced_ns,
                         text(m.scenario_digest),
                         text(m.supervisor),
                         text(m.scenario),
                         m.clock == barsim_msg_RUN_CLOCK_REALTIME ? ClockMode::kRealtime : ClockMode::kLockstep,
                         m.control_period,
                         m.last_step,
                         m.setpoints_total,
                         m.disturbances_total,
                         m.recorder};
}

barsim_msg_RunInfo to_msg(const RunAnnouncement& a) {
  barsim_msg_RunInfo m{};
  m.run_id = c_str(a.run_id);
  m.incarnation = a.incarnation;
  m.announced_ns = a.announced_ns;
  m.scenario_digest = c_str(a.scenario_digest);
  m.supervisor = c_str(a.supervisor);
  m.scenario = c_str(a.scenario);
  m.clock = a.clock == ClockMode::kRealtime ? barsim_msg_RUN_CLOCK_REALTIME : barsim_msg_RUN_CLOCK_LOCKSTEP;
  m.control_period = a.control_period;
  m.last_step = a.last_step;
  m.setpoints_total = a.setpoints_total;
  m.disturbances_total = a.disturbances_total;
  m.recorder = a.recorder;
  return m;
}

barsim_msg_Progress to_msg(const Progress& p) { return barsim_msg_Progress{p.step, p.t}; }
Progress from_msg(const barsim_msg_Progress& m) { return Progress{m.step, m.t}; }

barsim_msg_Assignment to_msg(const Assignment& a) {
  return barsim_msg_Assignment{a.vehicle_id, a.incarnation, c_str(a.origin), a.epoch};
}
Assignment from_msg(const barsim_msg_Assignment& m) {
  return Assignment{m.vehicle_id, m.incarnation, text(m.origin), m.epoch};
}

barsim_msg_Incident to_msg(const Incident& i) {
  return barsim_msg_Incident{i.step,           i.t,        static_cast<std::int32_t>(i.kind), i.vehicle_id, i.latency,
                             c_str(i.message), i.last_step};
}
Incident from_msg(const barsim_msg_Incident& m) {
  return Incident{m.step,          m.t,        static_cast<IncidentKind>(m.kind), m.vehicle_id, m.latency,
                  text(m.message), m.last_step};
}

barsim_msg_VehicleDescription to_msg(const VehicleDescription& d) {
  barsim_msg_VehicleDescription m{};
  m.vehicle_id = d.vehicle_id;
  m.mass = d.mass;
  m.cable_length = d.cable_length;
  m.attachment = d.attachment;
  // The IDL names each gain as the scenario does (core/control/gains.hpp).
#define BARSIM_COPY_GAIN(name, unit, positive) m.name = d.gains.name;
  BARSIM_VEHICLE_GAINS(BARSIM_COPY_GAIN)
#undef BARSIM_COPY_GAIN
  m.bar_mass_estimate = d.bar_mass_estimate;
  m.mass_estimate = d.mass_estimate;
  static_assert(std::size(decltype(m.saturation){}) == std::tuple_size_v<decltype(d.saturation)>);
  for (std::size_t ch = 0; ch < d.saturation.size(); ++ch) m.saturation[ch] = d.saturation[ch];
  m.hover_thrust = to_msg(d.hover_thrust);
  m.origin = c_str(d.origin);
  return m;
}

VehicleDescription from_msg(const barsim_msg_VehicleDescription& m) {
  VehicleDescription d;
  d.vehicle_id = m.vehicle_id;
  d.mass = m.mass;
  d.cable_length = m.cable_length;
  d.attachment = m.attachment;
#define BARSIM_COPY_GAIN(name, unit, positive) d.gains.name = m.name;
  BARSIM_VEHICLE_GAINS(BARSIM_COPY_GAIN)
#undef BARSIM_COPY_GAIN
  d.bar_mass_estimate = m.bar_mass_estimate;
  d.mass_estimate = m.mass_estimate;
  for (std::size_t ch = 0; ch < d.saturation.size(); ++ch) d.saturation[ch] = m.saturation[ch];
  d.hover_thrust = from_msg(m.hover_thrust);
  d.origin = text(m.origin);
  return d;
}

barsim_msg_Recorded to_msg(const Recorded& r) { return barsim_msg_Recorded{r.incarnation, r.rows}; }
Recorded from_msg(const barsim_msg_Recorded& m) { return Recorded{m.incarnation, m.rows}; }

barsim_msg_EventReport to_msg(const EventReport& r) {
  return barsim_msg_EventReport{static_cast<std::int32_t>(r.role),
                                r.id,
                                c_str(r.origin),
                                static_cast<std::int32_t>(r.kind),
                                r.sequence_number,
                                r.applied,
                                r.step,
                                c_str(r.reason)};
}
EventReport from_msg(const barsim_msg_EventReport& m) {
  return EventReport{static_cast<Role>(m.role), m.id,      text(m.origin), static_cast<ReportKind>(m.kind),
                     m.sequence_number,         m.applied, m.step,         text(m.reason)};
}

}  // namespace barsim::dds::cyclone
