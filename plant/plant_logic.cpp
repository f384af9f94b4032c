// PlantLogic: what comes in (commands, disturbances, confirmations, the
// agents' status: who flies which vehicle), the start-up and the end of the
// run. The steps are in plant_stepping.cpp.
#include "plant/plant_logic.hpp"

#include <fmt/format.h>

namespace barsim::plant {
namespace {

using Roster = dds::VehicleRoster;

constexpr std::uint32_t kRejectionsPrinted = 10;  // then every 100th

RecorderWatch::Settings recorder_settings(const Scenario& scenario, const PlantConfig& config) {
  return RecorderWatch::Settings{config.clock == dds::ClockMode::kLockstep, config.plant.rejoin_timeout,
                                 config.step_timeout, scenario.simulation.control_period,
                                 std::chrono::duration_cast<RecorderWatch::Buffer::Clock::duration>(
                                     std::chrono::duration<double>(2.0 * config.liveliness_lease))};
}

}  // namespace

PlantLogic::PlantLogic(const Scenario& scenario, const PlantConfig& config, Buffer& recording,
                       PlantTransport& transport)
    : scenario_(scenario),
      options_(config.plant),
      step_timeout_(config.step_timeout),
      h_(scenario_.simulation.control_period),
      last_step_(scenario_.simulation.steps()),
      lockstep_(config.clock == dds::ClockMode::kLockstep),
      recording_(recording),
      transport_(transport),
      admission_(scenario_.model, config.clock, config.plant.max_thrust_factor),
      plant_(scenario_.model, scenario_.simulation.plant(), initial_state(scenario_).x),
      disturbance_intake_("disturbance", scenario_.disturbances, scenario_.simulation.duration),
      gate_(disturbance_intake_.ledger(), static_cast<std::int64_t>(recording.capacity() / 2)),
      recorder_(recording, transport, recorder_settings(scenario_, config),
                [this](dds::IncidentKind kind, const std::string& message) { incident(kind, 0, 0.0, message); }) {}

void PlantLogic::reject(const std::string& reason) {
  ++rejected_commands_;
  const std::string kind = reason.substr(0, reason.find(':'));
  const std::uint32_t n = ++rejection_reasons_[kind];
  if (n <= kRejectionsPrinted || n % 100 == 0) {
    transport_.log(fmt::format("rejected a command ({} so far): {}", rejected_commands_, reason));
  }
  transport_.report_rejected(dds::ReportKind::kCommand, 0, k_, reason);
}

void PlantLogic::on_command(const dds::CommandSample& c, const dds::SampleInfo& info, int topic_vehicle) {
  // The policy (docs/reliability.md): a rejected command is dropped and
  // counted; the plant keeps waiting for a valid one (lockstep, up to the
  // step timeout) or holds the previous one (realtime).
  std::optional<std::int64_t> newest;  // of the vehicle's current agent
  if (c.vehicle_id >= 1 && c.vehicle_id <= kVehicles && vehicle(c.vehicle_id).valid) {
    newest = vehicle(c.vehicle_id).command.step;
  }
  if (const auto reason = admission_.reason_to_reject(c, topic_vehicle, roster_, k_, newest)) return reject(*reason);
  Vehicle& v = vehicle(c.vehicle_id);
  v.command = c;
  v.received = info.source_time_ns;
  v.valid = true;
  // The agent given the vehicle back answered a state sent since. Not its
  // answer to state k itself: an agent that was frozen may answer the state
  // it held before it hears that it lost the vehicle and got it back (its
  // status, heard again when it was discovered again, gave it back), and
  // the plant's state writer may not have matched its reader again yet
  // (seen on Fast DDS: state k+1 never reached it and the run stalled).
  if (c.step > v.rejoined_at_step) v.rejoining = false;
}

void PlantLogic::on_disturbance(const DisturbanceEvent& e) {
  const std::optional<std::string> problem = disturbance_intake_.admit(e);
  if (!problem) return disturbances_.add(e);
  ++rejected_disturbances_;
  transport_.log(fmt::format("rejected disturbance {} (t = {} s): {}", e.sequence, e.time, *problem));
  transport_.report_rejected(dds::ReportKind::kDisturbance, e.sequence, k_, *problem);
}

void PlantLogic::on_recorded(const dds::Recorded& m) {
  if (recorder_.on_recorded(m)) gate_.set_recorded(recording_.acknowledged());
}

void PlantLogic::incident(dds::IncidentKind kind, int vehicle, double latency, const std::string& message) {
  transport_.publish_incident(dds::Incident{k_, plant_.time(), kind, vehicle, latency, message, k_});
  transport_.log(message);
}

void PlantLogic::vehicle_lost(int id, const Roster::Agent& agent) {
  Vehicle& v = vehicle(id);
  v.rejoining = false;
  v.lost_at_step = k_;
  v.last_agent = agent.origin;
  const double latency = v.valid ? seconds_between(v.received, transport_.wall_clock_ns()) : 0.0;
  const bool hold = options_.on_vehicle_loss == PlantOptions::LossPolicy::kHold;
  const bool finished = after_the_last_step();
  const std::string what = finished    ? "after the last step, before it reported the end of its part"
                           : lockstep_ ? fmt::format("paused at step {}, waiting up to {} s for an agent to rejoin", k_,
                                                     options_.rejoin_timeout)
                           : hold      ? "holding its last command"
                                       : "aborting the run (--on-vehicle-loss abort)";
  incident(dds::IncidentKind::kLost, id, latency,
           fmt::format("vehicle {} lost at step {}: agent {}'s liveliness lapsed, detected {:.3f} s after its last "
                       "command; {}",
                       id, k_, agent.origin, latency, what));
  if (!lockstep_ && !hold && !finished) {
    throw std::runtime_error(
        fmt::format("plant: vehicle {}'s agent {} was lost at step {} (detected {:.3f} s after "
                    "its last command)",
                    id, agent.origin, k_, latency));
  }
}

void PlantLogic::apply(const std::vector<Roster::Event>& events) {
  for (const Roster::Event& e : events) {
    Vehicle& v = vehicle(e.vehicle);
    switch (e.change) {
      case Roster::Change::kAssigned:
      case Roster::Change::kRejoined:
        transport_.publish_assignment(
            dds::Assignment{e.vehicle, e.agent.incarnation, e.agent.origin, roster_.epoch(e.vehicle)});
        if (e.change == Roster::Change::kRejoined) {
          v.valid = false;  // the agent answers state k again, from the onboard state the plant holds
          v.rejoining = true;
          v.rejoined_at_step = k_;
          incident(dds::IncidentKind::kRejoined, e.vehicle, 0.0,
                   fmt::format("vehicle {} rejoined at step {}: agent {} took it over", e.vehicle, k_, e.agent.origin));
        }
        break;
      case Roster::Change::kLost:
        transport_.publish_assignment(dds::Assignment{e.vehicle, 0, "", roster_.epoch(e.vehicle)});
        vehicle_lost(e.vehicle, e.agent);
        break;
      case Roster::Change::kRefused:
        incident(dds::IncidentKind::kRefused, e.vehicle, 0.0,
                 fmt::format("refused agent {} for vehicle {}: it is flown by agent {}", e.agent.origin, e.vehicle,
                             e.owner ? e.owner->origin : std::string("another agent")));
        break;
    }
  }
}

void PlantLogic::on_status(const dds::StatusMessage& m, const dds::SampleInfo& info) {
  if (m.role != dds::Role::kAgent || m.id < 1 || m.id > kVehicles) return;
  if (info.valid_data && dds::terminal(m.phase)) agents_ended_.insert(m.incarnation);
  if (!info.alive) {
    // A process's status instance went not-alive (its own sample, or on a
    // status still unread): it left; lost if it flew its vehicle unfinished.
    const dds::PeerStatus* peer = transport_.peers().find(dds::Role::kAgent, m.id);
    const bool finished = peer != nullptr && peer->incarnation == m.incarnation && dds::terminal(peer->phase);
    return apply(roster_.left(m.id, m.incarnation, finished));
  }
  // After the last step there is nothing left to fly: no vehicle changes hands.
  if (!after_the_last_step() && (m.phase == dds::Phase::kReady || m.phase == dds::Phase::kRunning)) {
    apply(roster_.ready(m.id, Roster::Agent{m.incarnation, m.origin}));
  }
}

std::string PlantLogic::missing_vehicles() const {
  std::vector<std::string> missing;
  for (int id = 1; id <= kVehicles; ++id) {
    if (!roster_.owner(id)) missing.push_back(fmt::format("vehicle {}", id));
  }
  return fmt::format("{}", fmt::join(missing, ", "));
}

std::string PlantLogic::waiting_to_start(bool have_run_info) const {
  std::string missing = missing_vehicles();
  if (!have_run_info) missing += missing.empty() ? "the supervisor's run info" : ", the supervisor's run info";
  return missing;
}

void PlantLogic::join(bool recording) {
  recorder_.set_recording(recording);
  gate_.set_recording(recording);
}

bool PlantLogic::agents_ended() const {
  fail_if_peer_failed();
  const bool hold = !lockstep_ && options_.on_vehicle_loss == PlantOptions::LossPolicy::kHold;
  for (int id = 1; id <= kVehicles; ++id) {
    if (!roster_.lost(id) || hold) continue;  // realtime, holding: as a loss before the end
    throw std::runtime_error(
        fmt::format("plant: vehicle {}'s agent {} was lost after the last step, before it reported the end of its part "
                    "(every row is recorded)",
                    id, vehicle(id).last_agent));
  }
  const auto ended = [&](int id) {
    return !roster_.owner(id) || agents_ended_.contains(roster_.owner(id)->incarnation);
  };
  return ended(1) && ended(2);
}

std::string PlantLogic::agent_not_ended(double bound) const {
  const auto& owner1 = roster_.owner(1);
  const int id = !owner1 || agents_ended_.contains(owner1->incarnation) ? 2 : 1;
  return fmt::format("vehicle {}'s agent {} did not report the end of its part within {} s", id,
                     roster_.owner(id)->origin, bound);
}

bool PlantLogic::close_the_recording() {
  if (stage_ == PlantStage::kHandedOver || stage_ == PlantStage::kClosedEarly) return false;
  // A run that ends early still closes the row of its last state when that
  // state's commands are in (a physical fault closed it already).
  if (stage_ == PlantStage::kStepping && (!lockstep_ || answered(k_))) publish_epilogue();
  recording_.close();
  stage_ = stage_ == PlantStage::kFinished ? PlantStage::kHandedOver : PlantStage::kClosedEarly;
  return true;
}

std::string PlantLogic::done_report(double wall) const {
  return fmt::format(
      "done at step {} (t = {} s) in {:.3f} s wall: {:.0f} steps/s; {} commands and {} "
      "disturbances rejected; {} deadline misses{}",
      last_step_, plant_.time(), wall, static_cast<double>(last_step_) / wall, rejected_commands_,
      rejected_disturbances_, deadline_misses_,
      lockstep_ ? ""
                : fmt::format("; step lateness p99 {:.3f} ms, max {:.3f} ms", 1e3 * step_lateness_.quantile(0.99),
                              1e3 * step_lateness_.max()));
}

}  // namespace barsim::plant
