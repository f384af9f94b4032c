#include "bridge/agent_node.hpp"

#include <fmt/format.h>

#include "bridge/kit_types.hpp"
#include "runtime/main_support.hpp"
#include "runtime/run_close.hpp"

namespace barsim::bridge {
namespace {

std::unique_ptr<Law> made(const LawFactory& make_law, const Vehicle& vehicle) {
  std::unique_ptr<Law> law = make_law(vehicle);
  if (!law) throw dds::UsageError(fmt::format("agent {}: the law factory made no law", vehicle.id));
  return law;
}

}  // namespace

AgentNode::AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle,
                     const LawFactory& make_law)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      vehicle_(vehicle),
      index_(Model::index_of_id(vehicle)),
      h_(scenario_.simulation.control_period),
      lockstep_(options.clock == dds::ClockMode::kLockstep),
      vehicle_description_(vehicle_of(scenario_, index_, options.scenario.string())),
      law_(made(make_law, vehicle_description_)),
      described_(described_parameters(law_->parameters())),
      node_(options, signals, dds::Role::kAgent, vehicle, fmt::format("agent {}", vehicle)),
      commands_(node_.participant(), dds::command_topic(vehicle)),
      descriptions_(node_.participant(), dds::kVehicleTopic),
      reports_(node_),
      setpoint_intake_("setpoint", scenario_.setpoints, scenario_.simulation.duration) {
  using Wake = dds::Node::Wake;
  states_ = &node_.subscribe(dds::kStateTopic, [this](const auto& m, const auto&) { on_state(m); },
                             {.wake = Wake::kListener, .newest_only = !lockstep_});
  node_.subscribe(dds::kSetpointTopic, [this](const auto& m, const auto&) { on_setpoint(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { grant_ = m; }, {.wake = Wake::kListener});
  node_.subscribe(dds::kAssignmentTopic, [this](const auto& m, const auto&) { on_assignment(m); });
  node_.set_reaction([this] { advance(); });
}

void AgentNode::on_state(const dds::PlantSample& m) {
  if ((m.flags & dds::kStateEpilogue) != 0 || m.step <= answered_) return;
  if (!lockstep_) {
    pending_.clear();  // realtime: only the newest state matters
  } else if (!pending_.empty() && m.step <= pending_.back().step) {
    return;  // the current state again (the plant re-sends it while an agent rejoins)
  }
  pending_.push_back(m);
}

void AgentNode::on_assignment(const dds::Assignment& m) {
  if (m.vehicle_id != vehicle_) return;
  assignment_ = Assignment{m.incarnation, m.origin, m.epoch};
  if (!answering_) return;  // start() takes the first assignment
  if (m.incarnation == node_.incarnation() && m.epoch != epoch_) {
    // The plant lost this agent (it did not answer within its lease: it was
    // frozen) and gave the vehicle back: resume as a restarted agent does,
    // from the onboard state the plant holds with the current state.
    epoch_ = m.epoch;
    answered_ = -1;
    waiting_to_be_given_back_ = false;
    fmt::print(stderr, "{}: the plant gave vehicle {} back\n", node_.name(), vehicle_);
    advance();
  } else if (m.incarnation == 0 && !waiting_to_be_given_back_) {
    waiting_to_be_given_back_ = true;
    const std::string message = fmt::format(
        "the plant lost vehicle {} (this agent did not answer within its lease); waiting to be given it "
        "back",
        vehicle_);
    fmt::print(stderr, "{}: {}\n", node_.name(), message);
    // A fresh status sample: the plant gives the vehicle back to a live agent.
    node_.publish_status(dds::Phase::kRunning, std::max<std::int64_t>(answered_, 0), message);
  }
}

void AgentNode::on_setpoint(const SetpointEvent& e) {
  const std::optional<std::string> problem = setpoint_intake_.admit(e);
  if (!problem) {
    setpoints_.add(e);
    return;
  }
  ++setpoints_rejected_;
  const std::string message =
      fmt::format("rejected setpoint {} (t = {} s): {}; keeping the previous setpoint", e.sequence, e.time, *problem);
  fmt::print(stderr, "{}: {}\n", node_.name(), message);
  reports_.rejected(dds::ReportKind::kSetpoint, e.sequence, std::max<std::int64_t>(answered_, 0), *problem);
  node_.publish_status(answering_ ? dds::Phase::kRunning : dds::Phase::kStarting, std::max<std::int64_t>(answered_, 0),
                       message);
}

void AgentNode::fail_if_plant_failed() const {
  const dds::PeerTable& peers = node_.peers();
  if (peers.in_phase(dds::Role::kPlant, 0, {dds::Phase::kInterrupted})) {
    throw dds::Interrupted(fmt::format("agent {}: stopping because the plant was interrupted", vehicle_));
  }
  if (peers.in_phase(dds::Role::kPlant, 0, {dds::Phase::kFailed, dds::Phase::kStopped})) {
    throw std::runtime_error(
        fmt::format("agent {}: the plant ended the run: {}", vehicle_, peers.find(dds::Role::kPlant, 0)->message));
  }
  if (const auto gone = peers.lost({dds::Role::kPlant})) {
    throw std::runtime_error(fmt::format("agent {}: {}; stopping", vehicle_, *gone));
  }
}

void AgentNode::wait_for_assignment() {
  // A dead agent's assignment stands until the plant notices (its lease);
  // a replacement started at once waits for that instead of being refused.
  const double bound = 2.0 * options_.liveliness_lease + 1.0;
  std::optional<dds::Watchdog> flown_by_another;
  node_.wait_until(
      [&] {
        fail_if_plant_failed();
        if (assignment_ && assignment_->incarnation == node_.incarnation()) return true;
        if (!assignment_ || assignment_->incarnation == 0) {
          flown_by_another.reset();
        } else if (!flown_by_another) {
          flown_by_another.emplace(bound);
        } else if (flown_by_another->expired()) {
          throw Refused(fmt::format("agent {}: refused: vehicle {} is flown by agent {} (still live after {} s)",
                                    vehicle_, vehicle_, assignment_->origin, bound));
        }
        return false;
      },
      options_.startup_timeout,
      [&] {
        return fmt::format("the plant did not assign vehicle {} within {} s", vehicle_, options_.startup_timeout);
      });
  epoch_ = assignment_->epoch;
}

void AgentNode::start() {
  descriptions_.write(dds::vehicle_description(scenario_.model, index_, described_, node_.origin()));
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for the supervisor's run info and the plant");
  node_.wait_until(
      [&] { return node_.run_info().has_value(); }, options_.startup_timeout,
      [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*node_.run_info(), scenario_, options_.clock, node_.name());
  node_.wait_for_match(commands_.writer(), 1, "the plant's command reader", options_.startup_timeout);
  node_.wait_for_match(*states_, 1, "the plant's state writer", options_.startup_timeout);
  if (node_.run_info()->recorder) deliver_description();
  node_.publish_status(dds::Phase::kReady, 0, "ready");
  wait_for_assignment();
  fmt::print(stderr, "{}: ready ({} run, {}), vehicle {} assigned (run {})\n", node_.name(),
             dds::clock_name(options_.clock), dds::middleware_name(dds::chosen_middleware(options_)), vehicle_,
             node_.run_id());
}

void AgentNode::deliver_description() {
  // The recorder summarises this vehicle's law from the description: it must
  // hold it before the run starts. Discovery matches each pair of endpoints
  // on its own, and a short lockstep run can end before it matches this one
  // (seen with the agent on Fast DDS and the recorder on Cyclone, under load).
  node_.wait_for_match(descriptions_.writer(), 1, "the recorder's vehicle description reader",
                       options_.startup_timeout);
  if (!node_.unlocked([&] { return descriptions_.writer().wait_for_acks(options_.startup_timeout); })) {
    throw std::runtime_error(fmt::format("{}: the recorder did not acknowledge vehicle {}'s description within {} s",
                                         node_.name(), vehicle_, options_.startup_timeout));
  }
}

bool AgentNode::covered(std::int64_t k) const {
  // Lockstep: every setpoint effective by step k is in once a grant covering
  // k is, with as many setpoints as it says were issued.
  return grant_ && grant_->horizon_step >= k && setpoint_intake_.ledger().holds_first(grant_->setpoints_issued);
}

bool AgentNode::flying() const {
  return assignment_ && assignment_->incarnation == node_.incarnation() && assignment_->epoch == epoch_;
}

void AgentNode::advance() {
  if (!answering_ || !flying()) return;
  while (!pending_.empty() && !final_answered_) {
    if (lockstep_ && !covered(pending_.front().step)) return;
    answer(pending_.front());
    pending_.pop_front();
  }
  if (final_answered_) node_.notify();
}

void AgentNode::answer(const dds::PlantSample& sample) {
  const std::int64_t k = sample.step;
  const dds::HeldCommand& previous = sample.held[static_cast<size_t>(index_)];
  State state = state_of(sample);
  state.final = (sample.flags & dds::kStateFinal) != 0;
  if (answered_ < 0 && previous.step >= 0) {
    // Joining a run in progress (a restarted agent, or one given its vehicle
    // back): the law resumes from the onboard state the previous answer
    // reported with the command the plant holds.
    state.resume_from = Onboard{vector_of(previous.command.r_next), previous.command.xi_next};
    const std::string message = fmt::format(
        "rejoined at step {}: integrator and attitude re-initialised from the plant's state (xi = {:.6g} m s, "
        "r = ({:.4f}, {:.4f}, {:.4f}))",
        k, previous.command.xi_next, previous.command.r_next(0), previous.command.r_next(1),
        previous.command.r_next(2));
    fmt::print(stderr, "{}: {}\n", node_.name(), message);
    node_.publish_status(dds::Phase::kRunning, k, message);
  }
  if (const auto event = setpoints_.due(k, h_)) {
    setpoint_ = setpoint_of(*event);
    reports_.applied(dds::ReportKind::kSetpoint, event->sequence, k);
  }
  const dds::CommandSample command{vehicle_, k, node_.incarnation(),
                                   command_of(law_->update(state, setpoint_, vehicle_description_))};
  commands_.write(command);
  if (answered_ >= 0 && k > answered_ + 1) skipped_states_ += static_cast<std::uint64_t>(k - answered_ - 1);
  answered_ = k;
  final_answered_ = state.final;
}

void AgentNode::fail_if_a_needed_setpoint_was_refused() {
  // The state to answer next (lockstep), or the newest one answered
  // (realtime); lockstep answers only with every setpoint the grant counts.
  const std::int64_t k = pending_.empty() ? answered_ : pending_.front().step;
  if (k < 0) return;
  std::uint32_t needed = setpoints_due(scenario_.setpoints, k, h_);
  if (lockstep_ && grant_) needed = std::max(needed, grant_->setpoints_issued);
  std::optional<std::string> refusal = setpoint_intake_.ledger().blocking_refusal(needed);
  if (refusal) *refusal = fmt::format("{}; the run cannot go on without it (state {} waits for it)", *refusal, k);
  if (const auto given_up = needed_refusal_.check(refusal)) {
    throw std::runtime_error(fmt::format("agent {}: {}: stopping the run", vehicle_, *given_up));
  }
}

std::string AgentNode::stall_reason(double bound) const {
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

void AgentNode::follow_the_plant() {
  answering_ = true;
  advance();  // states that came during start-up
  struct Turn {
    AgentNode& a;
    bool done() const { return a.final_answered_; }
    void before_pump() {
      a.fail_if_plant_failed();
      const std::optional<Assignment>& given = a.assignment_;
      if (given && given->incarnation != 0 && given->incarnation != a.node_.incarnation()) {
        throw Refused(fmt::format("agent {}: vehicle {} was taken over by agent {} while this agent was not answering",
                                  a.vehicle_, a.vehicle_, given->origin));
      }
      a.fail_if_a_needed_setpoint_was_refused();
    }
    std::int64_t progress() const { return a.answered_; }
    bool held() const { return a.node_.peers().plant_paused() || a.waiting_to_be_given_back_; }
    std::string stall(double bound) const { return a.stall_reason(bound); }
    void after_pump() {}
  } turn{*this};
  // The plant waits up to one step timeout for this agent; it waits two for the plant.
  dds::follow(node_, {options_.startup_timeout, 2.0 * options_.step_timeout, 0.25}, turn);
}

std::string AgentNode::on_done() {
  // The plant holds every answer, and the recorder every report, before DONE:
  // the plant ends the run, and the recorder writes it, on that word.
  node_.unlocked([&] { return commands_.writer().wait_for_acks(options_.step_timeout); });
  reports_.deliver(options_.step_timeout);
  const std::string report = fmt::format("done at step {}; {} states skipped; {} setpoints rejected", answered_,
                                         skipped_states_, setpoints_rejected_);
  fmt::print(stderr, "{}: {}\n", node_.name(), report);
  return report;
}

void AgentNode::on_end(dds::Phase, const std::exception&) { reports_.deliver(options_.step_timeout); }

void AgentNode::run() {
  // A refused agent does not fly the vehicle: its status is the flying agent's.
  dds::drive(node_, *this, {dds::Departure::kAfterTheSupervisor, dds::Departure::kAfterTheSupervisor},
             options_.startup_timeout);
}

}  // namespace barsim::bridge
