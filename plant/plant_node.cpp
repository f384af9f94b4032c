#include "plant/plant_node.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace barsim::plant {
namespace {

constexpr std::int64_t kProgressEvery = 50;  // steps between progress reports

}  // namespace

PlantNode::PlantNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      h_(scenario_.simulation.control_period),
      last_step_(scenario_.simulation.steps()),
      lockstep_(options.clock == dds::ClockMode::kLockstep),
      node_(options, signals, barsim_msg_ROLE_PLANT, 0, "plant"),
      states_(node_.participant(), dds::kStateTopic),
      trajectory_(node_.participant()),
      progress_(node_.participant(), dds::kProgressTopic),
      plant_(scenario_.model, scenario_.simulation.plant(), initial_state(scenario_).x) {
  using Wake = dds::Node::Wake;
  commands_ = &node_.subscribe(dds::kCommandTopic,
                               [this](const auto& m, const auto& info) { on_command(m, info); }, Wake::kListener);
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { grant_ = m; }, Wake::kListener);
  node_.subscribe(dds::kDisturbanceTopic, [this](const auto& m, const auto&) {
    disturbances_.add(dds::from_msg(m));
    ++disturbances_received_;
  }, Wake::kListener);
  node_.subscribe(dds::kStatusTopic, [this](const auto& m, const auto& info) { on_status(m, info); });
  node_.subscribe(dds::kRunTopic, [this](const auto& m, const auto&) { run_ = dds::from_msg(m); });
  node_.set_reaction([this] {
    if (lockstep_) {
      advance();
    } else {
      node_.notify();  // the pacing loop waits for the first commands
    }
  });
}

void PlantNode::on_command(const barsim_msg_VehicleCommand& m, const dds_sample_info_t& info) {
  if (m.vehicle_id != 1 && m.vehicle_id != 2) {
    ++rejected_commands_;
    return;
  }
  Held& held = held_[static_cast<size_t>(m.vehicle_id - 1)];
  if (held.valid && m.step <= held.sample.step) return;  // an older answer overtaken by a newer one
  held = Held{dds::from_msg(m), info.source_timestamp, true};
}

void PlantNode::on_status(const barsim_msg_Status& m, const dds_sample_info_t& info) {
  if (const auto clash = peers_.update(m, info); clash && m.role == barsim_msg_ROLE_AGENT) {
    duplicate_ = fmt::format("vehicle {} is claimed by two agents: {} and {}; expected one agent per vehicle",
                             m.id, clash->first, clash->second);
  }
}

std::string PlantNode::missing_vehicles() const {
  std::vector<std::string> missing;
  for (int id = 1; id <= 2; ++id) {
    if (!peers_.in_phase(barsim_msg_ROLE_AGENT, id, {barsim_msg_PHASE_READY, barsim_msg_PHASE_RUNNING})) {
      missing.push_back(fmt::format("vehicle {}", id));
    }
  }
  return fmt::format("{}", fmt::join(missing, ", "));
}

void PlantNode::fail_if_peer_failed() const {
  if (duplicate_) throw std::runtime_error("plant: " + *duplicate_);
  if (const auto failure = peers_.failure()) throw std::runtime_error("plant: stopping because " + *failure);
}

void PlantNode::start() {
  node_.publish_status(barsim_msg_PHASE_STARTING, 0, "waiting for vehicles 1, 2 and the supervisor's run info");
  std::string waiting_for;
  dds::Watchdog watchdog(options_.startup_timeout);
  for (;;) {
    fail_if_peer_failed();
    std::string missing = missing_vehicles();
    if (!run_) missing += missing.empty() ? "the supervisor's run info" : ", the supervisor's run info";
    if (missing.empty()) break;
    if (missing != waiting_for) {
      waiting_for = missing;
      fmt::print(stderr, "plant: waiting for {}\n", waiting_for);
      node_.publish_status(barsim_msg_PHASE_STARTING, 0, "waiting for " + waiting_for);
    }
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted while starting");
    if (watchdog.expired()) {
      throw dds::WatchdogExpired(fmt::format("plant: still waiting for {} after {} s (startup timeout)", waiting_for,
                                             options_.startup_timeout));
    }
    node_.pump(std::min(1.0, watchdog.remaining()));
  }
  dds::check_run_info(*run_, scenario_, options_.clock, "plant");
  node_.wait_for_match(states_.writer(), 2, "the agents' state readers", options_.startup_timeout);
  node_.wait_for_match(commands_->reader(), 2, "the agents' command writers", options_.startup_timeout);
  if (run_->recorder) {
    node_.wait_for_match(trajectory_.writer(), 1, "the recorder's trajectory reader", options_.startup_timeout);
  }
  fail_if_peer_failed();
  fmt::print(stderr, "plant: vehicles 1 and 2 present; {} run of {} steps\n", dds::clock_name(options_.clock),
             last_step_);
  node_.publish_status(barsim_msg_PHASE_READY, 0, "ready");
  node_.publish_status(barsim_msg_PHASE_RUNNING, 0, "running");
}

bool PlantNode::answered(std::int64_t k) const {
  return held_[0].valid && held_[0].sample.step == k && held_[1].valid && held_[1].sample.step == k;
}

bool PlantNode::covered(std::int64_t k) const {
  return grant_ && grant_->horizon_step >= k && disturbances_received_ >= grant_->disturbances_issued;
}

void PlantNode::wait_for_grant(std::int64_t k, double timeout) {
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return covered(k);
      },
      timeout, [&] { return stall_reason(k - 1, timeout); });
}

std::string PlantNode::stall_reason(std::int64_t k, double bound) const {
  if (k >= 0 && !answered(k)) {
    std::vector<std::string> late;
    for (size_t j = 0; j < 2; ++j) {
      if (held_[j].valid && held_[j].sample.step == k) continue;
      late.push_back(held_[j].valid ? fmt::format("vehicle {} (last answered step {})", j + 1, held_[j].sample.step)
                                    : fmt::format("vehicle {} (no command yet)", j + 1));
    }
    return fmt::format("no command for step {} from {} within {} s", k, fmt::join(late, ", "), bound);
  }
  if (!grant_) return fmt::format("no time grant from the supervisor within {} s", bound);
  return fmt::format("no time grant covering step {} within {} s (granted up to step {}, {} of {} disturbances "
                     "received)",
                     k + 1, bound, grant_->horizon_step, disturbances_received_, grant_->disturbances_issued);
}

void PlantNode::wait_for_commands(std::int64_t k) {
  const double bound = k == 0 ? options_.startup_timeout : options_.step_timeout;
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return answered(k);
      },
      bound, [&] { return stall_reason(k, bound); });
}

void PlantNode::advance() {
  if (!stepping_ || finished_) return;
  while (k_ < last_step_ && answered(k_) && covered(k_ + 1)) {
    integrate(k_);
    publish_state(++k_);
  }
  if (k_ < last_step_ && answered(k_)) publish_progress(k_);  // held up by the grant: say where we are
  if (k_ == last_step_ && answered(k_)) {
    publish_epilogue();
    finished_ = true;
    node_.notify();
  }
}

void PlantNode::follow_lockstep() {
  // Publishing state k needs a grant covering k; integrating step k needs one
  // covering k+1, so that every disturbance overlapping [t_k, t_k+1] has been
  // issued and received. advance() does both as the data comes in.
  wait_for_grant(0, options_.startup_timeout);
  publish_state(0);
  stepping_ = true;
  advance();
  dds::Watchdog watchdog(options_.startup_timeout);
  std::int64_t seen = k_;
  while (!finished_) {
    fail_if_peer_failed();
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted");
    if (k_ != seen) {
      seen = k_;
      watchdog = dds::Watchdog(options_.step_timeout);
    }
    if (watchdog.expired()) throw dds::WatchdogExpired("plant: " + stall_reason(k_, watchdog.bound()));
    node_.pump(std::min(0.5, watchdog.remaining()));
    write_trajectory();
  }
  write_trajectory();
}

void PlantNode::run_realtime() {
  publish_state(0);
  for (k_ = 0; k_ < last_step_;) {
    wait_for_deadline(k_);
    integrate(k_);
    publish_state(++k_);
    write_trajectory();
  }
  wait_for_deadline(last_step_);
  publish_epilogue();
  write_trajectory();
}

void PlantNode::publish_state(std::int64_t k) {
  dds::PlantSample s;
  s.step = k;
  s.t = plant_.time();
  s.x = plant_.state();
  s.tension = plant_.tensions();
  s.residual = plant_.residual();
  s.held = applied_;
  s.flags = k == last_step_ ? barsim_msg_STATE_FINAL : 0u;
  publish(s);
  if (k % kProgressEvery == 0 || k == last_step_) publish_progress(k);
}

void PlantNode::publish_progress(std::int64_t k) {
  if (k == progress_reported_) return;
  progress_reported_ = k;
  progress_.write(barsim_msg_Progress{k, static_cast<double>(k) * h_});
}

void PlantNode::publish(const dds::PlantSample& sample) {
  const barsim_msg_SystemState m = dds::to_msg(sample);
  states_.write(m);
  if (trajectory_.add(m)) node_.notify();
}

void PlantNode::write_trajectory() {
  if (!trajectory_.has_closed()) return;
  auto batches = trajectory_.take_closed();
  node_.unlocked([&] {
    for (const auto& batch : batches) trajectory_.write(batch);
    return true;
  });
}

void PlantNode::wait_for_deadline(std::int64_t k) {
  // Realtime: step k is integrated at wall time start + (k+1) h with whatever
  // commands arrived by then (zero-order hold).
  if (k == 0) {
    wait_for_commands(0);
    wall_start_ = dds_time();
  }
  const dds_time_t deadline = wall_start_ + static_cast<dds_time_t>(std::llround(static_cast<double>(k + 1) * h_ * 1e9));
  while (dds_time() < deadline) {
    fail_if_peer_failed();
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted");
    node_.pump(static_cast<double>(deadline - dds_time()) * 1e-9);
  }
  for (int j = 0; j < 2; ++j) {
    if (held_[j].sample.step < k) ++deadline_misses_;
    const std::int64_t age = k - held_[j].sample.step;
    if (static_cast<double>(age) * h_ > options_.step_timeout) {
      throw std::runtime_error(fmt::format("plant: vehicle {}'s newest command is for step {}, {} steps ({:.3f} s) "
                                           "old at step {}: more than the step timeout of {} s",
                                           j + 1, held_[j].sample.step, age, static_cast<double>(age) * h_, k,
                                           options_.step_timeout));
    }
  }
}

std::array<dds::HeldCommand, 2> PlantNode::hold() const {
  const dds_time_t now = dds_time();
  std::array<dds::HeldCommand, 2> out;
  for (size_t j = 0; j < 2; ++j) {
    out[j] = dds::HeldCommand{held_[j].sample.step, static_cast<double>(now - held_[j].received) * 1e-9,
                              held_[j].sample.command};
  }
  return out;
}

void PlantNode::integrate(std::int64_t k) {
  applied_ = hold();
  const Loads disturbance = disturbances_.over_step(k, h_, plant_.state().n());
  plant_.step(with_thrust(disturbance, {applied_[0].command.thrust, applied_[1].command.thrust}));
}

void PlantNode::publish_epilogue() {
  dds::PlantSample s;
  s.step = last_step_;
  s.t = plant_.time();
  s.x = plant_.state();
  s.tension = plant_.tensions();
  s.residual = plant_.residual();
  s.held = hold();
  s.flags = barsim_msg_STATE_EPILOGUE;
  publish(s);
  trajectory_.close();
}

void PlantNode::run() {
  try {
    start();
    const auto started = std::chrono::steady_clock::now();
    if (lockstep_) {
      follow_lockstep();
    } else {
      run_realtime();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::string report =
        fmt::format("done at step {} (t = {} s) in {:.3f} s wall: {:.0f} steps/s; {} commands rejected; {} deadline "
                    "misses",
                    last_step_, plant_.time(), wall, static_cast<double>(last_step_) / wall, rejected_commands_,
                    deadline_misses_);
    node_.publish_status(barsim_msg_PHASE_DONE, last_step_, report);
    node_.unlocked([&] {
      return states_.writer().wait_for_acks(options_.step_timeout) &&
             trajectory_.writer().wait_for_acks(options_.step_timeout);
    });
    fmt::print(stderr, "plant: {}\n", report);
  } catch (const std::exception& e) {
    trajectory_.close();  // the recorder keeps every step published so far
    write_trajectory();
    node_.publish_status(barsim_msg_PHASE_FAILED, plant_.step_index(), e.what());
    throw;
  }
}

}  // namespace barsim::plant
