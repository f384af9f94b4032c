#include "uav_agent/agent_node.hpp"

#include <fmt/format.h>

namespace barsim::agent {

AgentNode::AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      vehicle_(vehicle),
      index_(Model::index_of_id(vehicle)),
      h_(scenario_.simulation.control_period),
      node_(options, signals, barsim_msg_ROLE_AGENT, vehicle, fmt::format("agent {}", vehicle)),
      states_(node_.participant(), dds::kStateTopic, options.clock == dds::ClockMode::kRealtime),
      setpoint_events_(node_.participant(), dds::kSetpointTopic),
      grants_(node_.participant(), dds::kGrantTopic),
      statuses_(node_.participant(), dds::kStatusTopic),
      runs_(node_.participant(), dds::kRunTopic),
      commands_(node_.participant(), dds::kCommandTopic),
      descriptions_(node_.participant(), dds::kVehicleTopic),
      controller_(scenario_.model, index_, scenario_.control.vehicles[static_cast<size_t>(index_)]) {
  const InitialState start = initial_state(scenario_);
  controller_.reset(start.r[static_cast<size_t>(index_)], start.xi[static_cast<size_t>(index_)]);
  node_.on(states_, [this](const auto& m, const auto&) { pending_.push_back(dds::from_msg(m)); });
  node_.on(setpoint_events_, [this](const auto& m, const auto&) {
    setpoints_.add(dds::from_msg(m));
    ++setpoints_received_;
  });
  node_.on(grants_, [this](const auto& m, const auto&) { grant_ = m; });
  node_.on(statuses_, [this](const auto& m, const auto& info) { peers_.update(m, info); });
  node_.on(runs_, [this](const auto& m, const auto&) { run_ = dds::from_msg(m); });
}

void AgentNode::fail_if_plant_gone() const {
  if (peers_.in_phase(barsim_msg_ROLE_PLANT, 0, {barsim_msg_PHASE_FAILED})) {
    throw std::runtime_error(fmt::format("agent {}: the plant failed: {}", vehicle_,
                                         peers_.find(barsim_msg_ROLE_PLANT, 0)->message));
  }
}

void AgentNode::start() {
  const std::string name = node_.name();
  descriptions_.write(dds::vehicle_description(scenario_.model, index_,
                                               scenario_.control.vehicles[static_cast<size_t>(index_)], node_.origin()));
  node_.publish_status(barsim_msg_PHASE_STARTING, 0, "waiting for the supervisor's run info");
  node_.wait_until([&] { return run_.has_value(); }, options_.startup_timeout,
                   [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*run_, scenario_, options_.clock, name);
  node_.publish_status(barsim_msg_PHASE_READY, 0, "ready");
  fmt::print(stderr, "{}: ready ({} run)\n", name, dds::clock_name(options_.clock));
}

bool AgentNode::next_state() {
  if (final_answered_) return false;
  const double timeout = answered_ < 0 ? options_.startup_timeout : 2.0 * options_.step_timeout;
  node_.wait_until(
      [&] {
        fail_if_plant_gone();
        return !pending_.empty();
      },
      timeout, [&] { return fmt::format("no state from the plant within {} s after step {}", timeout, answered_); });
  return true;
}

void AgentNode::wait_for_setpoints(std::int64_t k) {
  // Lockstep: answer step k only once every setpoint effective by then is here.
  node_.wait_until(
      [&] {
        fail_if_plant_gone();
        return grant_ && grant_->horizon_step >= k && setpoints_received_ >= grant_->setpoints_issued;
      },
      options_.step_timeout, [&] {
        return fmt::format("no time grant covering step {} with all its setpoints within {} s ({} setpoints "
                           "received{})",
                           k, options_.step_timeout, setpoints_received_,
                           grant_ ? fmt::format(" of {} issued", grant_->setpoints_issued) : std::string());
      });
}

void AgentNode::answer(const dds::PlantSample& state) {
  const std::int64_t k = state.step;
  if (options_.clock == dds::ClockMode::kLockstep) wait_for_setpoints(k);
  if (const auto event = setpoints_.due(k, h_)) controller_.set_setpoint(event->setpoint);
  if (answered_ < 0) {  // the plant reads commands; a volatile sample written before it matched would be lost
    node_.wait_until([&] { return commands_.writer().matched() >= 1; }, options_.startup_timeout, [&] {
      return fmt::format("the plant's command reader has not matched within {} s", options_.startup_timeout);
    });
  }
  dds::CommandSample sample{vehicle_, k, node_.incarnation(), controller_.update(state.x, h_)};
  commands_.write(dds::to_msg(sample));
  if (answered_ >= 0 && k > answered_ + 1) skipped_states_ += static_cast<std::uint64_t>(k - answered_ - 1);
  answered_ = k;
  final_answered_ = (state.flags & barsim_msg_STATE_FINAL) != 0;
}

void AgentNode::run() {
  try {
    start();
    while (next_state()) {
      std::vector<dds::PlantSample> batch;
      batch.swap(pending_);
      if (options_.clock == dds::ClockMode::kRealtime) batch.erase(batch.begin(), batch.end() - 1);  // newest only
      for (const dds::PlantSample& state : batch) {
        if (state.step <= answered_) continue;  // a duplicate
        answer(state);
      }
    }
    commands_.writer().wait_for_acks(options_.step_timeout);
    node_.publish_status(barsim_msg_PHASE_DONE, answered_,
                         fmt::format("done at step {}; {} states skipped", answered_, skipped_states_));
    fmt::print(stderr, "{}: done at step {}; {} states skipped\n", node_.name(), answered_, skipped_states_);
  } catch (const std::exception& e) {
    node_.publish_status(barsim_msg_PHASE_FAILED, answered_, e.what());
    throw;
  }
}

}  // namespace barsim::agent
