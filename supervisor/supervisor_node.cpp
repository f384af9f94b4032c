#include "supervisor/supervisor_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "runtime/run_close.hpp"

namespace barsim::supervisor {

SupervisorNode::SupervisorNode(const dds::NodeOptions& options, const SupervisorOptions& supervisor,
                               dds::ShutdownSignals& signals)
    : options_(options),
      supervisor_(supervisor),
      scenario_(dds::load_node_scenario(options)),
      h_(scenario_.simulation.control_period),
      last_step_(scenario_.simulation.steps()),
      horizon_steps_(std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(supervisor.horizon / h_)))),
      node_(options, signals, dds::Role::kSupervisor, 0, "supervisor"),
      runs_(node_.participant(), dds::kRunTopic, options.liveliness_lease),
      setpoints_(node_.participant(), dds::kSetpointTopic),
      disturbances_(node_.participant(), dds::kDisturbanceTopic),
      grants_(node_.participant(), dds::kGrantTopic) {
  node_.subscribe(dds::kProgressTopic, [this](const auto& m, const auto&) { plant_step_ = m.step; });
}

void SupervisorNode::fail_if_peer_failed() const {
  node_.peers().throw_if_ended("supervisor");
  // A recorder that is away holds the run up (the plant pauses for it and
  // ends the run if it does not come back); a lost plant ends it.
  if (const auto gone = node_.peers().lost({dds::Role::kPlant})) {
    throw std::runtime_error("supervisor: stopping because " + *gone);
  }
}

std::int64_t SupervisorNode::plant_step() const { return plant_step_; }

std::string SupervisorNode::phase_at(std::int64_t step) const {
  // The newest event in force: its label, or what it is.
  double latest = -1.0;
  std::string phase = "hover";
  for (size_t k = 0; k < scenario_.setpoints.size(); ++k) {
    const SetpointEvent& e = scenario_.setpoints[k];
    if (first_step_at(e.time, h_) <= step && e.time >= latest) {
      latest = e.time;
      phase = e.label.empty() ? fmt::format("setpoint {} of {}", k + 1, scenario_.setpoints.size()) : e.label;
    }
  }
  for (size_t k = 0; k < scenario_.disturbances.size(); ++k) {
    const DisturbanceEvent& e = scenario_.disturbances[k];
    if (first_step_at(e.time, h_) <= step && e.time >= latest) {
      latest = e.time;
      phase = e.label.empty() ? fmt::format("disturbance {} of {}", k + 1, scenario_.disturbances.size()) : e.label;
    }
  }
  return phase;
}

void SupervisorNode::wait_for_participants() {
  const dds::RunAnnouncement run{
      node_.run_id(),
      node_.origin(),
      scenario_.name,
      options_.clock,
      h_,
      last_step_,
      static_cast<std::uint32_t>(scenario_.setpoints.size()),
      static_cast<std::uint32_t>(scenario_.disturbances.size()),
      supervisor_.recorder};
  runs_.write(run);
  fmt::print(stderr, "supervisor: run {} on domain {}\n", node_.run_id(), options_.domain);
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for the plant");
  const dds::PeerTable& peers = node_.peers();

  const auto missing = [&] {
    std::vector<std::string> out;
    if (!peers.in_phase(dds::Role::kPlant, 0, {dds::Phase::kReady, dds::Phase::kRunning})) {
      out.emplace_back("plant");
    }
    if (supervisor_.recorder && !peers.in_phase(dds::Role::kRecorder, 0, {dds::Phase::kReady, dds::Phase::kRunning})) {
      out.emplace_back("recorder");
    }
    return out;
  };
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return missing().empty();
      },
      // The plant itself waits up to the startup timeout for the agents.
      2.0 * options_.startup_timeout,
      [&] {
        return fmt::format("still waiting for {} after {} s", fmt::join(missing(), ", "),
                           2.0 * options_.startup_timeout);
      });
  fmt::print(stderr, "supervisor: everyone is ready; granting {} s ahead\n", static_cast<double>(horizon_steps_) * h_);
}

void SupervisorNode::grant(std::int64_t horizon) {
  while (setpoints_issued_ < scenario_.setpoints.size() &&
         first_step_at(scenario_.setpoints[setpoints_issued_].time, h_) <= horizon) {
    setpoints_.write(scenario_.setpoints[setpoints_issued_++]);
  }
  while (disturbances_issued_ < scenario_.disturbances.size() &&
         first_step_at(scenario_.disturbances[disturbances_issued_].time, h_) <= horizon) {
    disturbances_.write(scenario_.disturbances[disturbances_issued_++]);
  }
  grants_.write(dds::TimeGrant{horizon, static_cast<double>(horizon) * h_,
                               static_cast<std::uint32_t>(setpoints_issued_),
                               static_cast<std::uint32_t>(disturbances_issued_)});
  granted_ = horizon;
}

void SupervisorNode::follow_the_plant() {
  std::string phase;
  dds::Watchdog progress(3.0 * options_.step_timeout + options_.startup_timeout);
  std::int64_t seen = -1;
  while (!node_.peers().in_phase(dds::Role::kPlant, 0, {dds::Phase::kDone})) {
    fail_if_peer_failed();
    const std::int64_t step = plant_step();
    if (step != seen || node_.peers().plant_paused()) {
      seen = step;
      progress.restart();
    }
    // Keep the grant at least half a horizon ahead of the plant.
    if (granted_ < last_step_ && step + horizon_steps_ / 2 >= granted_) {
      grant(std::min(last_step_, step + horizon_steps_));
    }
    if (const std::string now = phase_at(step); now != phase) {
      phase = now;
      node_.publish_status(dds::Phase::kRunning, step, "phase: " + phase);
    }
    if (node_.shutdown_requested()) throw dds::Interrupted("supervisor: interrupted");
    if (progress.expired()) {
      throw dds::WatchdogExpired(
          fmt::format("supervisor: the plant made no progress for {} s (at step {})", progress.bound(), step));
    }
    node_.pump(progress.remaining());
  }
}

void SupervisorNode::wait_for_recorder() {
  if (!supervisor_.recorder) return;
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return node_.peers().in_phase(dds::Role::kRecorder, 0, {dds::Phase::kDone});
      },
      options_.startup_timeout,
      [&] { return fmt::format("the recorder did not finish within {} s", options_.startup_timeout); });
}

void SupervisorNode::run() {
  try {
    wait_for_participants();
    grant(std::min(last_step_, horizon_steps_));
    follow_the_plant();
    wait_for_recorder();
    node_.publish_status(dds::Phase::kDone, last_step_, "the run is over");
    fmt::print(stderr, "supervisor: the run is over ({} steps)\n", last_step_);
  } catch (const dds::Interrupted& e) {
    node_.publish_status(dds::Phase::kInterrupted, plant_step(), e.what());
    throw;
  } catch (const std::exception& e) {
    node_.publish_status(dds::Phase::kFailed, plant_step(), e.what());
    dds::stay_until_ended(node_, node_.peers(), dds::Role::kRecorder, dds::EndOf::kStatus, options_.startup_timeout);
    throw;
  }
}

}  // namespace barsim::supervisor
