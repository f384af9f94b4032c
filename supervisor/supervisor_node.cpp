#include "supervisor/supervisor_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "runtime/run_close.hpp"

namespace barsim::supervisor {
namespace {

constexpr double kFollowPoll = 0.25;  // [s]

}  // namespace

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
  const dds::RunAnnouncement run{node_.run_id(),
                                 node_.incarnation(),
                                 dds::wall_clock_ns(),
                                 scenario_.digest,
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
        yield_to_an_earlier_announcement();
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

void SupervisorNode::yield_to_an_earlier_announcement() const {
  // Two supervisors given one run id at the same moment both find it free
  // (run_lobby.hpp): the one that announced later leaves before issuing
  // anything, as a newcomer would have.
  const std::optional<dds::RunAnnouncement> holder = node_.holder_of_the_run();
  if (!holder || holder->incarnation == node_.incarnation()) return;
  throw dds::PlaceTaken(
      fmt::format("supervisor: run {} on domain {} is taken: its supervisor is {} (scenario \"{}\"), "
                  "which announced it first; this process takes no part (give it another --run-id)",
                  node_.run_id(), options_.domain, holder->supervisor, holder->scenario));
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
  struct Turn {
    SupervisorNode& s;
    std::string phase;
    bool done() const { return s.node_.peers().in_phase(dds::Role::kPlant, 0, {dds::Phase::kDone}); }
    void before_pump() {
      s.fail_if_peer_failed();
      const std::int64_t step = s.plant_step();
      // Keep the grant at least half a horizon ahead of the plant.
      if (s.granted_ < s.last_step_ && step + s.horizon_steps_ / 2 >= s.granted_) {
        s.grant(std::min(s.last_step_, step + s.horizon_steps_));
      }
      if (const std::string now = s.phase_at(step); now != phase) {
        phase = now;
        s.node_.publish_status(dds::Phase::kRunning, step, "phase: " + phase);
      }
    }
    std::int64_t progress() const { return s.plant_step(); }
    bool held() const { return s.node_.peers().plant_paused(); }
    std::string stall(double bound) const {
      return fmt::format("the plant made no progress for {} s (at step {})", bound, s.plant_step());
    }
    void after_pump() {}
  } turn{*this, ""};
  // Pumps at least every kFollowPoll: a loss stands a while after it is
  // noticed (peers.hpp), and nothing wakes the waitset when it does.
  const double bound = 3.0 * options_.step_timeout + options_.startup_timeout;
  dds::follow(node_, {bound, bound, kFollowPoll}, turn);
}

void SupervisorNode::wait_for_recorder() {
  if (!supervisor_.recorder) return;
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        // A recorder whose lease lapsed may be stopped and come back: the
        // plant waits for it. Once the plant has left too, it said its last
        // word while this process did not run (it was stopped), or never will.
        const auto recorder_gone = node_.peers().lost({dds::Role::kRecorder});
        if (recorder_gone && node_.peers().gone(dds::Role::kPlant, 0)) {
          throw std::runtime_error(
              fmt::format("supervisor: {}, and the plant has left: the run ended without this process hearing how",
                          *recorder_gone));
        }
        return node_.peers().in_phase(dds::Role::kRecorder, 0, {dds::Phase::kDone});
      },
      options_.startup_timeout,
      [&] { return fmt::format("the recorder did not finish within {} s", options_.startup_timeout); });
}

void SupervisorNode::on_start() {
  wait_for_participants();
  grant(std::min(last_step_, horizon_steps_));
}

std::string SupervisorNode::on_done() {
  wait_for_recorder();
  fmt::print(stderr, "supervisor: the run is over ({} steps)\n", last_step_);
  return "the run is over";
}

void SupervisorNode::run() {
  // The first to leave a run, once the recorder has written it; when the run
  // failed, after the recorder's final status.
  dds::drive(node_, *this, {dds::Departure::kAtOnce, dds::Departure::kAfterTheRecorder}, options_.startup_timeout);
}

}  // namespace barsim::supervisor
