#include "uav_agent/agent_node.hpp"

#include <fmt/format.h>

namespace barsim::agent {

AgentNode::AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      vehicle_(vehicle),
      index_(Model::index_of_id(vehicle)),
      h_(scenario_.simulation.control_period),
      lockstep_(options.clock == dds::ClockMode::kLockstep),
      node_(options, signals, barsim_msg_ROLE_AGENT, vehicle, fmt::format("agent {}", vehicle)),
      commands_(node_.participant(), dds::kCommandTopic),
      descriptions_(node_.participant(), dds::kVehicleTopic),
      controller_(scenario_.model, index_, scenario_.control.vehicles[static_cast<size_t>(index_)]) {
  const InitialState start = initial_state(scenario_);
  controller_.reset(start.r[static_cast<size_t>(index_)], start.xi[static_cast<size_t>(index_)]);
  using Wake = dds::Node::Wake;
  states_ = &node_.subscribe(dds::kStateTopic, [this](const auto& m, const auto&) { on_state(m); },
                             Wake::kListener, /*newest_only=*/!lockstep_);
  node_.subscribe(dds::kSetpointTopic, [this](const auto& m, const auto&) {
    setpoints_.add(dds::from_msg(m));
    ++setpoints_received_;
  }, Wake::kListener);
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { grant_ = m; }, Wake::kListener);
  node_.subscribe(dds::kStatusTopic, [this](const auto& m, const auto& info) { peers_.update(m, info); });
  node_.subscribe(dds::kRunTopic, [this](const auto& m, const auto&) { run_ = dds::from_msg(m); });
  node_.set_reaction([this] { advance(); });
}

void AgentNode::on_state(const barsim_msg_SystemState& m) {
  if ((m.flags & barsim_msg_STATE_EPILOGUE) != 0 || m.step <= answered_) return;
  if (!lockstep_) pending_.clear();  // realtime: only the newest state matters
  pending_.push_back(dds::from_msg(m));
}

void AgentNode::fail_if_plant_failed() const {
  if (peers_.in_phase(barsim_msg_ROLE_PLANT, 0, {barsim_msg_PHASE_FAILED})) {
    throw std::runtime_error(fmt::format("agent {}: the plant failed: {}", vehicle_,
                                         peers_.find(barsim_msg_ROLE_PLANT, 0)->message));
  }
}

void AgentNode::start() {
  descriptions_.write(dds::vehicle_description(scenario_.model, index_,
                                               scenario_.control.vehicles[static_cast<size_t>(index_)], node_.origin()));
  node_.publish_status(barsim_msg_PHASE_STARTING, 0, "waiting for the supervisor's run info and the plant");
  node_.wait_until([&] { return run_.has_value(); }, options_.startup_timeout,
                   [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*run_, scenario_, options_.clock, node_.name());
  node_.wait_for_match(commands_.writer(), 1, "the plant's command reader", options_.startup_timeout);
  node_.wait_for_match(states_->reader(), 1, "the plant's state writer", options_.startup_timeout);
  node_.publish_status(barsim_msg_PHASE_READY, 0, "ready");
  fmt::print(stderr, "{}: ready ({} run)\n", node_.name(), dds::clock_name(options_.clock));
}

bool AgentNode::covered(std::int64_t k) const {
  // Lockstep: every setpoint effective by step k is in once a grant covering
  // k is, with as many setpoints as it says were issued.
  return grant_ && grant_->horizon_step >= k && setpoints_received_ >= grant_->setpoints_issued;
}

void AgentNode::advance() {
  if (!answering_) return;
  while (!pending_.empty() && !final_answered_) {
    if (lockstep_ && !covered(pending_.front().step)) return;
    answer(pending_.front());
    pending_.pop_front();
  }
  if (final_answered_) node_.notify();
}

void AgentNode::answer(const dds::PlantSample& state) {
  const std::int64_t k = state.step;
  if (const auto event = setpoints_.due(k, h_)) controller_.set_setpoint(event->setpoint);
  const dds::CommandSample sample{vehicle_, k, node_.incarnation(), controller_.update(state.x, h_)};
  commands_.write(dds::to_msg(sample));
  if (answered_ >= 0 && k > answered_ + 1) skipped_states_ += static_cast<std::uint64_t>(k - answered_ - 1);
  answered_ = k;
  final_answered_ = (state.flags & barsim_msg_STATE_FINAL) != 0;
}

std::string AgentNode::stall_reason(double bound) const {
  if (!pending_.empty()) {
    return fmt::format("state {} arrived but no time grant covering it with all its setpoints within {} s ({} "
                       "setpoints received{})",
                       pending_.front().step, bound, setpoints_received_,
                       grant_ ? fmt::format(" of {} issued", grant_->setpoints_issued) : std::string());
  }
  return fmt::format("no state from the plant within {} s after step {}", bound, answered_);
}

void AgentNode::follow_the_plant() {
  answering_ = true;
  advance();  // states that came during start-up
  dds::Watchdog watchdog(options_.startup_timeout);
  std::int64_t seen = answered_;
  while (!final_answered_) {
    fail_if_plant_failed();
    if (node_.shutdown_requested()) throw dds::Interrupted(node_.name() + ": interrupted");
    if (answered_ != seen) {
      seen = answered_;
      watchdog = dds::Watchdog(2.0 * options_.step_timeout);  // the plant waits up to one step timeout for us
    }
    if (watchdog.expired()) throw dds::WatchdogExpired(node_.name() + ": " + stall_reason(watchdog.bound()));
    node_.pump(std::min(0.5, watchdog.remaining()));
  }
}

void AgentNode::run() {
  try {
    start();
    follow_the_plant();
    node_.unlocked([&] { return commands_.writer().wait_for_acks(options_.step_timeout); });
    node_.publish_status(barsim_msg_PHASE_DONE, answered_,
                         fmt::format("done at step {}; {} states skipped", answered_, skipped_states_));
    fmt::print(stderr, "{}: done at step {}; {} states skipped\n", node_.name(), answered_, skipped_states_);
  } catch (const std::exception& e) {
    node_.publish_status(barsim_msg_PHASE_FAILED, answered_, e.what());
    throw;
  }
}

}  // namespace barsim::agent
