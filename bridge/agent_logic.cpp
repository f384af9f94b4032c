#include "bridge/agent_logic.hpp"

#include <fmt/format.h>

#include "bridge/kit_types.hpp"

namespace barsim::bridge {

AgentLogic::AgentLogic(const Scenario& scenario, dds::ClockMode clock, std::uint32_t incarnation, Law& law,
                       const Vehicle& vehicle, AgentTransport& transport)
    : scenario_(scenario),
      h_(scenario.simulation.control_period),
      lockstep_(clock == dds::ClockMode::kLockstep),
      incarnation_(incarnation),
      index_(Model::index_of_id(vehicle.id)),
      law_(law),
      vehicle_(vehicle),
      transport_(transport),
      sensor_(scenario.simulation.sensing[static_cast<size_t>(index_)], index_, scenario.simulation.seed, h_,
              SensedParts::kWholeState),  // a kit law may read any part of the state
      setpoint_intake_("setpoint", scenario.setpoints, scenario.simulation.duration) {}

void AgentLogic::on_state(const dds::PlantSample& m) {
  if ((m.flags & dds::kStateEpilogue) != 0 || m.step <= answered_) return;
  if (!lockstep_) {
    pending_.clear();  // realtime: only the newest state matters
  } else if (!pending_.empty() && m.step <= pending_.back().step) {
    return;  // the current state again (the plant re-sends it while an agent rejoins)
  }
  pending_.push_back(m);
}

void AgentLogic::on_assignment(const dds::Assignment& m) {
  if (m.vehicle_id != vehicle_.id) return;
  assignment_ = m;
  // Joining, start_answering() takes the assignment; finished, nothing is left to answer.
  if (stage_ == AgentStage::kStarting || stage_ == AgentStage::kFinished) return;
  if (m.incarnation == incarnation_ && m.epoch != epoch_) {
    // The plant lost this agent (it did not answer within its lease: it was
    // frozen) and gave the vehicle back: resume as a restarted agent does,
    // from the onboard state the plant holds with the current state.
    epoch_ = m.epoch;
    answered_ = -1;
    stage_ = AgentStage::kFlying;
    transport_.note(fmt::format("the plant gave vehicle {} back", vehicle_.id));
    advance();
  } else if (m.incarnation == 0 && stage_ == AgentStage::kFlying) {
    stage_ = AgentStage::kAwaitingReturn;
    const std::string message = fmt::format(
        "the plant lost vehicle {} (this agent did not answer within its lease); waiting to be given it "
        "back",
        vehicle_.id);
    transport_.note(message);
    // A fresh status sample: the plant gives the vehicle back to a live agent.
    transport_.publish_status(dds::Phase::kRunning, status_step(), message);
  }
}

void AgentLogic::on_setpoint(const SetpointEvent& e) {
  const std::optional<std::string> problem = setpoint_intake_.admit(e);
  if (!problem) {
    setpoints_.add(e);
    return;
  }
  ++setpoints_rejected_;
  const std::string message =
      fmt::format("rejected setpoint {} (t = {} s): {}; keeping the previous setpoint", e.sequence, e.time, *problem);
  transport_.note(message);
  transport_.report_rejected(dds::ReportKind::kSetpoint, e.sequence, status_step(), *problem);
  transport_.publish_status(stage_ == AgentStage::kStarting ? dds::Phase::kStarting : dds::Phase::kRunning,
                            status_step(), message);
}

Holder AgentLogic::holder() const {
  if (!assignment_ || assignment_->incarnation == 0) return Holder::kNobody;
  return assignment_->incarnation == incarnation_ ? Holder::kThisAgent : Holder::kAnotherAgent;
}

std::string AgentLogic::flown_by_another(double bound) const {
  return fmt::format("agent {}: refused: vehicle {} is flown by agent {} (still live after {} s)", vehicle_.id,
                     vehicle_.id, assignment_->origin, bound);
}

void AgentLogic::start_answering() {
  epoch_ = assignment_->epoch;
  stage_ = AgentStage::kFlying;
  advance();  // states that came during start-up
}

bool AgentLogic::covered(std::int64_t k) const {
  // Lockstep: every setpoint effective by step k is in once a grant covering
  // k is, with as many setpoints as it says were issued.
  return grant_ && grant_->horizon_step >= k && setpoint_intake_.ledger().holds_first(grant_->setpoints_issued);
}

bool AgentLogic::flying() const {
  return assignment_ && assignment_->incarnation == incarnation_ && assignment_->epoch == epoch_;
}

void AgentLogic::advance() {
  if (stage_ != AgentStage::kFlying || !flying()) return;
  while (!pending_.empty() && stage_ == AgentStage::kFlying) {
    if (lockstep_ && !covered(pending_.front().step)) return;
    answer(pending_.front());
    pending_.pop_front();
  }
  if (finished()) transport_.notify();
}

void AgentLogic::answer(const dds::PlantSample& sample) {
  const std::int64_t k = sample.step;
  if (answered_ < 0) sensor_.restart();  // the first state answered since joining: no sample before it
  // The law is given the vehicle's measurement of the state, as in barsim sim (core/run/closed_loop.cpp).
  const MechanicalState& seen = sensor_.measure(sample.x, k);
  State state = state_of(sample, seen);
  state.final = (sample.flags & dds::kStateFinal) != 0;
  const dds::HeldCommand& previous = sample.held[static_cast<size_t>(index_)];
  if (answered_ < 0 && previous.step >= 0) resume(state, previous);
  if (const auto event = setpoints_.due(k, h_)) {
    setpoint_ = setpoint_of(*event);
    transport_.report_applied(dds::ReportKind::kSetpoint, event->sequence, k);
  }
  VehicleCommand command = command_of(law_.update(state, setpoint_, vehicle_));
  command.measured = measurement_of(seen, index_);
  // An exact sensor's measurement is the state itself: no write on the step's path for it.
  if (!sensor_.settings().exact()) transport_.publish_measurement({vehicle_.id, k, command.measured});
  transport_.publish_command({vehicle_.id, k, incarnation_, command});
  if (answered_ >= 0 && k > answered_ + 1) skipped_states_ += static_cast<std::uint64_t>(k - answered_ - 1);
  answered_ = k;
  if (state.final) stage_ = AgentStage::kFinished;
}

void AgentLogic::resume(State& state, const dds::HeldCommand& previous) {
  // Joining a run in progress (a restarted agent, or one given its vehicle
  // back): the law resumes from the onboard state the previous answer
  // reported with the command the plant holds.
  const VehicleCommand& held = previous.command;
  state.resume_from = Onboard{vector_of(held.r_next), held.xi_next};
  const std::string message = fmt::format(
      "rejoined at step {}: integrator and attitude re-initialised from the plant's state (xi = {:.6g} m s, "
      "r = ({:.4f}, {:.4f}, {:.4f}))",
      state.step, held.xi_next, held.r_next(0), held.r_next(1), held.r_next(2));
  transport_.note(message);
  transport_.publish_status(dds::Phase::kRunning, state.step, message);
}

void AgentLogic::check_the_plant() const {
  const dds::PeerTable& peers = transport_.peers();
  if (peers.in_phase(dds::Role::kPlant, 0, {dds::Phase::kInterrupted})) {
    throw dds::Interrupted(fmt::format("agent {}: stopping because the plant was interrupted", vehicle_.id));
  }
  if (peers.in_phase(dds::Role::kPlant, 0, {dds::Phase::kFailed, dds::Phase::kStopped})) {
    throw std::runtime_error(
        fmt::format("agent {}: the plant ended the run: {}", vehicle_.id, peers.find(dds::Role::kPlant, 0)->message));
  }
  if (const auto gone = peers.lost({dds::Role::kPlant})) {
    throw std::runtime_error(fmt::format("agent {}: {}; stopping", vehicle_.id, *gone));
  }
}

void AgentLogic::check_the_run() {
  check_the_plant();
  if (holder() == Holder::kAnotherAgent) {
    throw Refused(fmt::format("agent {}: vehicle {} was taken over by agent {} while this agent was not answering",
                              vehicle_.id, vehicle_.id, assignment_->origin));
  }
  if (const auto given_up = needed_refusal_.check(needed_setpoint_refusal())) {
    throw std::runtime_error(fmt::format("agent {}: {}: stopping the run", vehicle_.id, *given_up));
  }
}

std::optional<std::string> AgentLogic::needed_setpoint_refusal() const {
  // The state to answer next (lockstep), or the newest one answered
  // (realtime); lockstep answers only with every setpoint the grant counts.
  const std::int64_t k = pending_.empty() ? answered_ : pending_.front().step;
  if (k < 0) return std::nullopt;
  std::uint32_t needed = setpoints_due(scenario_.setpoints, k, h_);
  if (lockstep_ && grant_) needed = std::max(needed, grant_->setpoints_issued);
  const std::optional<std::string> refusal = setpoint_intake_.ledger().blocking_refusal(needed);
  if (!refusal) return std::nullopt;
  return fmt::format("{}; the run cannot go on without it (state {} waits for it)", *refusal, k);
}

bool AgentLogic::held() const { return transport_.peers().plant_paused() || stage_ == AgentStage::kAwaitingReturn; }

std::string AgentLogic::stall_reason(double bound) const {
  if (!pending_.empty()) {
    const auto& ledger = setpoint_intake_.ledger();
    const auto missing = grant_ ? ledger.first_missing(grant_->setpoints_issued) : std::nullopt;
    return fmt::format(
        "state {} arrived but {} within {} s", pending_.front().step,
        !grant_ || grant_->horizon_step < pending_.front().step
            ? "no time grant covering it"
            : fmt::format("not setpoint {} (granted with {} issued)", *missing, grant_->setpoints_issued),
        bound);
  }
  return fmt::format("no state from the plant within {} s after step {}", bound, answered_);
}

std::string AgentLogic::done_report() const {
  return fmt::format("done at step {}; {} states skipped; {} setpoints rejected", answered_, skipped_states_,
                     setpoints_rejected_);
}

}  // namespace barsim::bridge
