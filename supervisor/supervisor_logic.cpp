#include "supervisor/supervisor_logic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/run_lobby.hpp"

namespace barsim::supervisor {

SupervisorLogic::SupervisorLogic(const Scenario& scenario, const SupervisorOptions& options,
                                 SupervisorIdentity identity, SupervisorTransport& transport)
    : scenario_(scenario),
      options_(options),
      identity_(std::move(identity)),
      transport_(transport),
      h_(scenario.simulation.control_period),
      last_step_(scenario.simulation.steps()),
      horizon_steps_(std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(options.horizon / h_)))) {}

void SupervisorLogic::announce(std::int64_t announced_ns) {
  transport_.announce(dds::RunAnnouncement{
      identity_.run_id, identity_.incarnation, announced_ns, scenario_.digest, identity_.origin, scenario_.name,
      identity_.clock, h_, last_step_, static_cast<std::uint32_t>(scenario_.setpoints.size()),
      static_cast<std::uint32_t>(scenario_.disturbances.size()), options_.recorder, scenario_.simulation.seed});
  transport_.note(fmt::format("run {} on domain {}", identity_.run_id, identity_.domain));
  transport_.publish_status(dds::Phase::kStarting, 0, "waiting for the plant");
}

void SupervisorLogic::check_the_peers() const {
  const dds::PeerTable& peers = transport_.peers();
  peers.throw_if_ended("supervisor");
  // A recorder that is away holds the run up (the plant pauses for it and
  // ends the run if it does not come back); a lost plant ends it.
  if (const auto gone = peers.lost({dds::Role::kPlant})) {
    throw std::runtime_error("supervisor: stopping because " + *gone);
  }
}

void SupervisorLogic::check_the_place() const {
  // Two supervisors given one run id at the same moment both find it free
  // (run_lobby.hpp), and discovery has no order: a newcomer may hear the
  // run's plant before the supervisor that holds the run. The one that
  // announced later leaves as soon as it hears the other's announcement:
  // before its first grant, mid-run or at the end. Before its first grant,
  // a lockstep plant already stepping tells it as much: it runs only once
  // granted (plant_node.cpp).
  const std::optional<dds::RunAnnouncement> holder = transport_.holder_of_the_run();
  if (holder && holder->incarnation != identity_.incarnation) {
    throw dds::PlaceTaken(
        fmt::format("supervisor: run {} on domain {} is taken: its supervisor is {} (scenario \"{}\"), "
                    "which announced it first; this process takes no part (give it another --run-id)",
                    identity_.run_id, identity_.domain, holder->supervisor, holder->scenario));
  }
  if (granted_ >= 0 || identity_.clock != dds::ClockMode::kLockstep) return;
  const dds::PeerStatus* plant = transport_.peers().find(dds::Role::kPlant, 0);
  if (plant == nullptr || !(plant->phase == dds::Phase::kRunning || plant->phase == dds::Phase::kPaused)) return;
  throw dds::PlaceTaken(
      dds::taken_message("supervisor", identity_.run_id, identity_.domain,
                         {dds::Claim::Outcome::kTaken,
                          fmt::format("its plant is {} ({} at step {}), granted by a supervisor not heard yet",
                                      plant->origin, dds::phase_name(plant->phase), plant->step),
                          "a run has one supervisor: give this process another --run-id, or none for a new run"}));
}

std::vector<std::string> SupervisorLogic::missing() const {
  const dds::PeerTable& peers = transport_.peers();
  std::vector<std::string> out;
  if (!peers.in_phase(dds::Role::kPlant, 0, {dds::Phase::kReady, dds::Phase::kRunning})) out.emplace_back("plant");
  if (options_.recorder && !peers.in_phase(dds::Role::kRecorder, 0, {dds::Phase::kReady, dds::Phase::kRunning})) {
    out.emplace_back("recorder");
  }
  return out;
}

void SupervisorLogic::start() {
  transport_.note(fmt::format("everyone is ready; granting {} s ahead", static_cast<double>(horizon_steps_) * h_));
  grant(std::min(last_step_, horizon_steps_));
}

void SupervisorLogic::grant(std::int64_t horizon) {
  const auto& setpoints = scenario_.setpoints;
  while (setpoints_issued_ < setpoints.size() && first_step_at(setpoints[setpoints_issued_].time, h_) <= horizon) {
    transport_.publish_setpoint(setpoints[setpoints_issued_++]);
  }
  const auto& disturbances = scenario_.disturbances;
  while (disturbances_issued_ < disturbances.size() &&
         first_step_at(disturbances[disturbances_issued_].time, h_) <= horizon) {
    transport_.publish_disturbance(disturbances[disturbances_issued_++]);
  }
  transport_.publish_grant(dds::TimeGrant{horizon, static_cast<double>(horizon) * h_,
                                          static_cast<std::uint32_t>(setpoints_issued_),
                                          static_cast<std::uint32_t>(disturbances_issued_)});
  granted_ = horizon;
}

void SupervisorLogic::advance() {
  check_the_place();
  const std::int64_t step = plant_step_;
  // Keep the grant at least half a horizon ahead of the plant.
  if (granted_ < last_step_ && step + horizon_steps_ / 2 >= granted_) {
    grant(std::min(last_step_, step + horizon_steps_));
  }
  if (std::string now = phase_at(step); now != phase_) {
    phase_ = std::move(now);
    transport_.publish_status(dds::Phase::kRunning, step, "phase: " + phase_);
  }
}

std::string SupervisorLogic::phase_at(std::int64_t step) const {
  double latest = -1.0;
  std::string phase = "hover";
  const auto take = [&](const auto& events, const char* kind) {
    for (size_t k = 0; k < events.size(); ++k) {
      const auto& e = events[k];
      if (first_step_at(e.time, h_) <= step && e.time >= latest) {
        latest = e.time;
        phase = e.label.empty() ? fmt::format("{} {} of {}", kind, k + 1, events.size()) : e.label;
      }
    }
  };
  take(scenario_.setpoints, "setpoint");
  take(scenario_.disturbances, "disturbance");
  return phase;
}

bool SupervisorLogic::finished() const {
  return transport_.peers().in_phase(dds::Role::kPlant, 0, {dds::Phase::kDone});
}

bool SupervisorLogic::held() const { return transport_.peers().plant_paused(); }

std::string SupervisorLogic::stall_reason(double bound) const {
  return fmt::format("the plant made no progress for {} s (at step {})", bound, plant_step_);
}

bool SupervisorLogic::recorder_done() const {
  check_the_place();  // never end as if this run were its own
  if (!options_.recorder) return true;
  check_the_peers();
  // A recorder whose lease lapsed may be stopped and come back: the plant
  // waits for it. Once the plant has left too, it said its last word while
  // this process did not run (it was stopped), or never will.
  const dds::PeerTable& peers = transport_.peers();
  const auto recorder_gone = peers.lost({dds::Role::kRecorder});
  if (recorder_gone && peers.gone(dds::Role::kPlant, 0)) {
    throw std::runtime_error(fmt::format(
        "supervisor: {}, and the plant has left: the run ended without this process hearing how", *recorder_gone));
  }
  return peers.in_phase(dds::Role::kRecorder, 0, {dds::Phase::kDone});
}

std::string SupervisorLogic::finish() {
  transport_.note(fmt::format("the run is over ({} steps)", last_step_));
  return "the run is over";
}

}  // namespace barsim::supervisor
