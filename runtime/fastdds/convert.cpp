#include "runtime/fastdds/convert.hpp"

#include <cstddef>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "core/control/gains.hpp"

namespace barsim::dds::fastdds {

static_assert(wire::VEHICLES == kVehicles, "idl/barsim.idl's VEHICLES is barsim::kVehicles");
static_assert(std::tuple_size_v<std::remove_reference_t<decltype(wire::SystemState{}.tension())>> == kVehicles &&
                  std::tuple_size_v<std::remove_reference_t<decltype(wire::SystemState{}.held())>> == kVehicles &&
                  std::tuple_size_v<std::remove_reference_t<decltype(wire::SystemState{}.p_vehicle())>> == kVehicles &&
                  std::tuple_size_v<std::remove_reference_t<decltype(wire::SystemState{}.v_vehicle())>> == kVehicles,
              "SystemState's arrays have VEHICLES elements");
static_assert(wire::STATE_FINAL == kStateFinal && wire::STATE_SLACK == kStateSlack &&
              wire::STATE_EPILOGUE == kStateEpilogue && wire::STATE_FAULT == kStateFault);
static_assert(wire::TRAJECTORY_BATCH == StateBatch::kCapacity);
static_assert(wire::ROLE_PLANT == static_cast<int>(Role::kPlant) &&
              wire::ROLE_AGENT == static_cast<int>(Role::kAgent) &&
              wire::ROLE_SUPERVISOR == static_cast<int>(Role::kSupervisor) &&
              wire::ROLE_RECORDER == static_cast<int>(Role::kRecorder) &&
              wire::ROLE_LAUNCHER == static_cast<int>(Role::kLauncher));
static_assert(wire::PHASE_STARTING == static_cast<int>(Phase::kStarting) &&
              wire::PHASE_READY == static_cast<int>(Phase::kReady) &&
              wire::PHASE_RUNNING == static_cast<int>(Phase::kRunning) &&
              wire::PHASE_FAILED == static_cast<int>(Phase::kFailed) &&
              wire::PHASE_DONE == static_cast<int>(Phase::kDone) &&
              wire::PHASE_STOPPED == static_cast<int>(Phase::kStopped) &&
              wire::PHASE_INTERRUPTED == static_cast<int>(Phase::kInterrupted) &&
              wire::PHASE_PAUSED == static_cast<int>(Phase::kPaused));
static_assert(wire::INCIDENT_FAULT == static_cast<int>(IncidentKind::kFault) &&
              wire::INCIDENT_LOST == static_cast<int>(IncidentKind::kLost) &&
              wire::INCIDENT_REJOINED == static_cast<int>(IncidentKind::kRejoined) &&
              wire::INCIDENT_REFUSED == static_cast<int>(IncidentKind::kRefused) &&
              wire::INCIDENT_ROWS_LOST == static_cast<int>(IncidentKind::kRowsLost));
static_assert(wire::REPORT_SETPOINT == static_cast<int>(ReportKind::kSetpoint) &&
              wire::REPORT_DISTURBANCE == static_cast<int>(ReportKind::kDisturbance) &&
              wire::REPORT_COMMAND == static_cast<int>(ReportKind::kCommand));
static_assert(wire::TARGET_BAR == static_cast<int>(DisturbanceTarget::kBar) &&
              wire::TARGET_VEHICLE1 == static_cast<int>(DisturbanceTarget::kVehicle1) &&
              wire::TARGET_VEHICLE2 == static_cast<int>(DisturbanceTarget::kVehicle2));

wire::Vec3 to_msg(const Vector3& v) {
  wire::Vec3 m;
  m.x(v(0));
  m.y(v(1));
  m.z(v(2));
  return m;
}

Vector3 from_msg(const wire::Vec3& v) { return Vector3(v.x(), v.y(), v.z()); }

wire::AgentCommand to_msg(const VehicleCommand& c) {
  wire::AgentCommand m;
  m.u(to_msg(c.u));
  m.thrust(to_msg(c.thrust));
  m.r(to_msg(c.r));
  m.xi(c.xi);
  m.saturated(c.saturated);
  m.r_next(to_msg(c.r_next));
  m.xi_next(c.xi_next);
  return m;
}

VehicleCommand from_msg(const wire::AgentCommand& m) {
  VehicleCommand c;
  c.u = from_msg(m.u());
  c.thrust = from_msg(m.thrust());
  c.r = from_msg(m.r());
  c.xi = m.xi();
  c.saturated = m.saturated();
  c.r_next = from_msg(m.r_next());
  c.xi_next = m.xi_next();
  return c;
}

wire::HeldCommand to_msg(const HeldCommand& h) {
  wire::HeldCommand m;
  m.step(h.step);
  m.age(h.age);
  m.command(to_msg(h.command));
  return m;
}

HeldCommand from_msg(const wire::HeldCommand& m) { return HeldCommand{m.step(), m.age(), from_msg(m.command())}; }

wire::SystemState to_msg(const PlantSample& s) {
  wire::SystemState m;
  m.step(s.step);
  m.t(s.t);
  m.p(to_msg(s.x.p()));
  m.n(to_msg(s.x.n()));
  m.v(to_msg(s.x.v()));
  m.w(to_msg(s.x.w()));
  for (int i = 0; i < kVehicles; ++i) {
    const auto j = static_cast<std::size_t>(i);
    m.p_vehicle()[j] = to_msg(s.x.p_vehicle(i));
    m.v_vehicle()[j] = to_msg(s.x.v_vehicle(i));
    m.tension()[j] = s.tension[j];
    m.held()[j] = to_msg(s.held[j]);
  }
  m.residual(s.residual);
  m.lateness(s.lateness);
  m.rejected_commands(s.rejected_commands);
  m.flags(s.flags);
  return m;
}

PlantSample from_msg(const wire::SystemState& m) {
  PlantSample s;
  s.step = m.step();
  s.t = m.t();
  s.x.p() = from_msg(m.p());
  s.x.n() = from_msg(m.n());
  s.x.v() = from_msg(m.v());
  s.x.w() = from_msg(m.w());
  for (int i = 0; i < kVehicles; ++i) {
    const auto j = static_cast<std::size_t>(i);
    s.x.p_vehicle(i) = from_msg(m.p_vehicle()[j]);
    s.x.v_vehicle(i) = from_msg(m.v_vehicle()[j]);
    s.tension[j] = m.tension()[j];
    s.held[j] = from_msg(m.held()[j]);
  }
  s.residual = m.residual();
  s.lateness = m.lateness();
  s.rejected_commands = m.rejected_commands();
  s.flags = m.flags();
  return s;
}

wire::StateBatch to_msg(const StateBatch& b) {
  if (b.states.size() > StateBatch::kCapacity) throw std::logic_error("a batch of more than TRAJECTORY_BATCH states");
  wire::StateBatch m;
  m.states().reserve(b.states.size());
  for (const PlantSample& s : b.states) m.states().push_back(to_msg(s));
  return m;
}

StateBatch from_msg(const wire::StateBatch& m) {
  StateBatch b;
  b.states.reserve(m.states().size());
  for (const wire::SystemState& s : m.states()) b.states.push_back(from_msg(s));
  return b;
}

wire::VehicleCommand to_msg(const CommandSample& c) {
  wire::VehicleCommand m;
  m.vehicle_id(c.vehicle_id);
  m.step(c.step);
  m.incarnation(c.incarnation);
  m.command(to_msg(c.command));
  return m;
}

CommandSample from_msg(const wire::VehicleCommand& m) {
  return CommandSample{m.vehicle_id(), m.step(), m.incarnation(), from_msg(m.command())};
}

wire::Setpoint to_msg(const SetpointEvent& e) {
  wire::Setpoint m;
  m.sequence_number(e.sequence);
  m.effective_time(e.time);
  m.position(to_msg(e.setpoint.p_W));
  m.yaw(e.setpoint.yaw);
  m.pitch(e.setpoint.pitch);
  m.normal_force(e.setpoint.normal_force);
  m.label(e.label);
  return m;
}

SetpointEvent from_msg(const wire::Setpoint& m) {
  return SetpointEvent{m.sequence_number(), m.effective_time(),
                       PoseSetpoint{from_msg(m.position()), m.yaw(), m.pitch(), m.normal_force()}, m.label()};
}

wire::Disturbance to_msg(const DisturbanceEvent& e) {
  wire::Disturbance m;
  m.sequence_number(e.sequence);
  m.effective_time(e.time);
  m.duration(e.duration);
  m.target(static_cast<std::int32_t>(e.target));
  m.force(to_msg(e.force));
  m.bar_offset(e.bar_offset);
  m.label(e.label);
  return m;
}

DisturbanceEvent from_msg(const wire::Disturbance& m) {
  return DisturbanceEvent{
      m.sequence_number(), m.effective_time(), m.duration(), static_cast<DisturbanceTarget>(m.target()),
      from_msg(m.force()), m.bar_offset(),     m.label()};
}

wire::Status to_msg(const StatusMessage& s) {
  wire::Status m;
  m.role(static_cast<std::int32_t>(s.role));
  m.id(s.id);
  m.incarnation(s.incarnation);
  m.phase(static_cast<std::int32_t>(s.phase));
  m.step(s.step);
  m.origin(s.origin);
  m.message(s.message);
  return m;
}

StatusMessage from_msg(const wire::Status& m) {
  return StatusMessage{static_cast<Role>(m.role()),
                       m.id(),
                       m.incarnation(),
                       static_cast<Phase>(m.phase()),
                       m.step(),
                       m.origin(),
                       m.message()};
}

wire::TimeGrant to_msg(const TimeGrant& g) {
  wire::TimeGrant m;
  m.horizon_step(g.horizon_step);
  m.horizon_time(g.horizon_time);
  m.setpoints_issued(g.setpoints_issued);
  m.disturbances_issued(g.disturbances_issued);
  return m;
}

TimeGrant from_msg(const wire::TimeGrant& m) {
  return TimeGrant{m.horizon_step(), m.horizon_time(), m.setpoints_issued(), m.disturbances_issued()};
}

wire::RunInfo to_msg(const RunAnnouncement& a) {
  wire::RunInfo m;
  m.run_id(a.run_id);
  m.incarnation(a.incarnation);
  m.announced_ns(a.announced_ns);
  m.scenario_digest(a.scenario_digest);
  m.supervisor(a.supervisor);
  m.scenario(a.scenario);
  m.clock(a.clock == ClockMode::kRealtime ? wire::RUN_CLOCK_REALTIME : wire::RUN_CLOCK_LOCKSTEP);
  m.control_period(a.control_period);
  m.last_step(a.last_step);
  m.setpoints_total(a.setpoints_total);
  m.disturbances_total(a.disturbances_total);
  m.recorder(a.recorder);
  return m;
}

RunAnnouncement from_msg(const wire::RunInfo& m) {
  return RunAnnouncement{m.run_id(),
                         m.incarnation(),
                         m.announced_ns(),
                         m.scenario_digest(),
                         m.supervisor(),
                         m.scenario(),
                         m.clock() == wire::RUN_CLOCK_REALTIME ? ClockMode::kRealtime : ClockMode::kLockstep,
                         m.control_period(),
                         m.last_step(),
                         m.setpoints_total(),
                         m.disturbances_total(),
                         m.recorder()};
}

wire::Progress to_msg(const Progress& p) {
  wire::Progress m;
  m.step(p.step);
  m.t(p.t);
  return m;
}

Progress from_msg(const wire::Progress& m) { return Progress{m.step(), m.t()}; }

wire::Assignment to_msg(const Assignment& a) {
  wire::Assignment m;
  m.vehicle_id(a.vehicle_id);
  m.incarnation(a.incarnation);
  m.origin(a.origin);
  m.epoch(a.epoch);
  return m;
}

Assignment from_msg(const wire::Assignment& m) {
  return Assignment{m.vehicle_id(), m.incarnation(), m.origin(), m.epoch()};
}

wire::Incident to_msg(const Incident& i) {
  wire::Incident m;
  m.step(i.step);
  m.t(i.t);
  m.kind(static_cast<std::int32_t>(i.kind));
  m.vehicle_id(i.vehicle_id);
  m.latency(i.latency);
  m.message(i.message);
  m.last_step(i.last_step);
  return m;
}

Incident from_msg(const wire::Incident& m) {
  return Incident{m.step(),    m.t(),        static_cast<IncidentKind>(m.kind()), m.vehicle_id(), m.latency(),
                  m.message(), m.last_step()};
}

wire::VehicleDescription to_msg(const VehicleDescription& d) {
  wire::VehicleDescription m;
  m.vehicle_id(d.vehicle_id);
  m.mass(d.mass);
  m.cable_length(d.cable_length);
  m.attachment(d.attachment);
  // The IDL names each gain as the scenario does (core/control/gains.hpp).
#define BARSIM_COPY_GAIN(name, unit, positive) m.name(d.gains.name);
  BARSIM_VEHICLE_GAINS(BARSIM_COPY_GAIN)
#undef BARSIM_COPY_GAIN
  m.bar_mass_estimate(d.bar_mass_estimate);
  m.mass_estimate(d.mass_estimate);
  static_assert(std::tuple_size_v<std::decay_t<decltype(m.saturation())>> == std::tuple_size_v<decltype(d.saturation)>);
  for (std::size_t ch = 0; ch < d.saturation.size(); ++ch) m.saturation()[ch] = d.saturation[ch];
  m.hover_thrust(to_msg(d.hover_thrust));
  m.origin(d.origin);
  return m;
}

VehicleDescription from_msg(const wire::VehicleDescription& m) {
  VehicleDescription d;
  d.vehicle_id = m.vehicle_id();
  d.mass = m.mass();
  d.cable_length = m.cable_length();
  d.attachment = m.attachment();
#define BARSIM_COPY_GAIN(name, unit, positive) d.gains.name = m.name();
  BARSIM_VEHICLE_GAINS(BARSIM_COPY_GAIN)
#undef BARSIM_COPY_GAIN
  d.bar_mass_estimate = m.bar_mass_estimate();
  d.mass_estimate = m.mass_estimate();
  for (std::size_t ch = 0; ch < d.saturation.size(); ++ch) d.saturation[ch] = m.saturation()[ch];
  d.hover_thrust = from_msg(m.hover_thrust());
  d.origin = m.origin();
  return d;
}

wire::Recorded to_msg(const Recorded& r) {
  wire::Recorded m;
  m.incarnation(r.incarnation);
  m.rows(r.rows);
  return m;
}

Recorded from_msg(const wire::Recorded& m) { return Recorded{m.incarnation(), m.rows()}; }

wire::EventReport to_msg(const EventReport& r) {
  wire::EventReport m;
  m.role(static_cast<std::int32_t>(r.role));
  m.id(r.id);
  m.origin(r.origin);
  m.kind(static_cast<std::int32_t>(r.kind));
  m.sequence_number(r.sequence_number);
  m.applied(r.applied);
  m.step(r.step);
  m.reason(r.reason);
  return m;
}

EventReport from_msg(const wire::EventReport& m) {
  return EventReport{static_cast<Role>(m.role()), m.id(),      m.origin(), static_cast<ReportKind>(m.kind()),
                     m.sequence_number(),         m.applied(), m.step(),   m.reason()};
}

}  // namespace barsim::dds::fastdds
