#include "plant/plant_node.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace barsim::plant {
namespace {

constexpr std::int64_t kProgressEvery = 10;  // steps between progress statuses

}  // namespace

PlantNode::PlantNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      h_(scenario_.simulation.control_period),
      last_step_(scenario_.simulation.steps()),
      node_(options, signals, barsim_msg_ROLE_PLANT, 0, "plant"),
      commands_(node_.participant(), dds::kCommandTopic),
      grants_(node_.participant(), dds::kGrantTopic),
      disturbance_events_(node_.participant(), dds::kDisturbanceTopic),
      statuses_(node_.participant(), dds::kStatusTopic),
      runs_(node_.participant(), dds::kRunTopic),
      states_(node_.participant(), dds::kStateTopic),
      plant_(scenario_.model, scenario_.simulation.plant(), initial_state(scenario_).x) {
  node_.on(commands_, [this](const auto& m, const auto& info) { on_command(m, info); });
  node_.on(grants_, [this](const auto& m, const auto&) { grant_ = m; });
  node_.on(disturbance_events_, [this](const auto& m, const auto&) {
    disturbances_.add(dds::from_msg(m));
    ++disturbances_received_;
  });
  node_.on(statuses_, [this](const auto& m, const auto& info) { on_status(m, info); });
  node_.on(runs_, [this](const auto& m, const auto&) { run_ = dds::from_msg(m); });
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
  const std::int32_t readers = 2 + (run_->recorder ? 1 : 0);
  node_.wait_until([&] { return states_.writer().matched() >= readers; }, options_.startup_timeout, [&] {
    return fmt::format("the state topic has {} of {} expected readers (agents{})", states_.writer().matched(),
                       readers, run_->recorder ? " and recorder" : "");
  });
  fail_if_peer_failed();
  fmt::print(stderr, "plant: vehicles 1 and 2 present; {} run of {} steps\n", dds::clock_name(options_.clock),
             last_step_);
  node_.publish_status(barsim_msg_PHASE_READY, 0, "ready");
}

void PlantNode::wait_for_grant(std::int64_t k, double timeout) {
  const auto covered = [&] {
    return grant_ && grant_->horizon_step >= k && disturbances_received_ >= grant_->disturbances_issued;
  };
  if (covered()) return;
  node_.publish_status(barsim_msg_PHASE_RUNNING, k, fmt::format("waiting for a time grant covering step {}", k));
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return covered();
      },
      timeout,
      [&] {
        return grant_ ? fmt::format("no time grant covering step {} within {} s (granted up to step {}, {} of {} "
                                    "disturbances received)",
                                    k, timeout, grant_->horizon_step, disturbances_received_,
                                    grant_->disturbances_issued)
                      : fmt::format("no time grant from the supervisor within {} s", timeout);
      });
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
  states_.write(dds::to_msg(s));
  if (k % kProgressEvery == 0 || k == last_step_) {
    node_.publish_status(barsim_msg_PHASE_RUNNING, k, fmt::format("t = {:.3f} s", s.t));
  }
}

void PlantNode::wait_for_commands(std::int64_t k) {
  const auto answered = [&](int j) { return held_[j].valid && held_[j].sample.step == k; };
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return answered(0) && answered(1);
      },
      k == 0 ? options_.startup_timeout : options_.step_timeout,
      [&] {
        std::vector<std::string> late;
        for (int j = 0; j < 2; ++j) {
          if (!answered(j)) {
            late.push_back(held_[j].valid ? fmt::format("vehicle {} (last answered step {})", j + 1,
                                                        held_[j].sample.step)
                                          : fmt::format("vehicle {} (no command yet)", j + 1));
          }
        }
        return fmt::format("no command for step {} from {} within {} s", k, fmt::join(late, ", "),
                           k == 0 ? options_.startup_timeout : options_.step_timeout);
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
  if (options_.clock == dds::ClockMode::kLockstep) {
    wait_for_commands(last_step_);
  } else {
    wait_for_deadline(last_step_);
  }
  dds::PlantSample s;
  s.step = last_step_;
  s.t = plant_.time();
  s.x = plant_.state();
  s.tension = plant_.tensions();
  s.residual = plant_.residual();
  s.held = hold();
  s.flags = barsim_msg_STATE_EPILOGUE;
  states_.write(dds::to_msg(s));
}

void PlantNode::run() {
  try {
    start();
    const bool lockstep = options_.clock == dds::ClockMode::kLockstep;
    // Publishing state k needs a grant covering k; integrating step k needs
    // one covering k+1, so that every disturbance overlapping [t_k, t_k+1]
    // has been issued (and received).
    if (lockstep) wait_for_grant(0, options_.startup_timeout);
    const auto started = std::chrono::steady_clock::now();
    publish_state(0);
    for (std::int64_t k = 0; k < last_step_; ++k) {
      if (lockstep) {
        wait_for_commands(k);
        wait_for_grant(k + 1, options_.step_timeout);
      } else {
        wait_for_deadline(k);
      }
      integrate(k);
      publish_state(k + 1);
    }
    publish_epilogue();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::string report =
        fmt::format("done at step {} (t = {} s) in {:.3f} s wall: {:.0f} steps/s; {} commands rejected; {} deadline "
                    "misses",
                    last_step_, plant_.time(), wall, static_cast<double>(last_step_) / wall, rejected_commands_,
                    deadline_misses_);
    node_.publish_status(barsim_msg_PHASE_DONE, last_step_, report);
    states_.writer().wait_for_acks(options_.step_timeout);
    fmt::print(stderr, "plant: {}\n", report);
  } catch (const std::exception& e) {
    node_.publish_status(barsim_msg_PHASE_FAILED, plant_.step_index(), e.what());
    throw;
  }
}

}  // namespace barsim::plant
