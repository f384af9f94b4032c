// PlantLogic: the steps. Lockstep advances as the data comes in and pauses
// for what is away; realtime steps at the deadlines the node waits for.
// Each step integrates the bar, the vehicles and the cables over [t_k,
// t_k+1] with the commands held (zero-order hold) through the vehicles'
// actuators and the disturbances averaged over the step (core/sim/plant.hpp),
// and checks the physics.
#include <fmt/format.h>

#include <algorithm>

#include "plant/plant_logic.hpp"
#include "runtime/protocol/watchdog.hpp"

namespace barsim::plant {
namespace {

// Steps between progress reports. The supervisor grants on them, half a
// horizon ahead (500 steps by default at 100 Hz), and barsim run prints
// them. A lockstep run reaches 20,000 steps/s, where a report every 50 steps
// would be 400 reports a second, each woken for and acknowledged by the loop's
// threads (docs/performance.md, "Lockstep at the exchange's limit").
constexpr std::int64_t kProgressEveryLockstep = 250;
constexpr std::int64_t kProgressEveryRealtime = 50;

}  // namespace

dds::LockstepGate::Answers PlantLogic::answers() const {
  dds::LockstepGate::Answers a;
  for (int id = 1; id <= kVehicles; ++id) {
    if (vehicle(id).valid && roster_.owner(id)) a[static_cast<size_t>(id - 1)] = vehicle(id).command.step;
  }
  return a;
}

void PlantLogic::react() {
  if (lockstep_ && stage_ == PlantStage::kStepping) return advance();
  transport_.wake();  // the node's thread waits for this data (the first grant, realtime commands)
}

void PlantLogic::start_stepping() {
  // Publishing state k needs a grant covering k; integrating step k needs one
  // covering k+1, so that every disturbance overlapping [t_k, t_k+1] has been
  // issued and received. advance() does both as the data comes in.
  publish_state(0);
  stage_ = PlantStage::kStepping;
  rejoin_deadline_ = transport_.now() + std::chrono::duration_cast<PlantTransport::Clock::duration>(
                                            std::chrono::duration<double>(options_.rejoin_timeout));
  if (lockstep_) advance();
}

void PlantLogic::advance() {
  if (stage_ != PlantStage::kStepping) return;
  while (k_ < last_step_ && gate_.open(k_, answers())) {
    integrate(k_);
    if (fault_) return transport_.wake();
    publish_state(++k_);
  }
  if (k_ < last_step_ && answered(k_)) publish_progress(k_);  // held up by the grant: say where we are
  if (k_ == last_step_ && answered(k_)) {
    publish_epilogue();
    stage_ = PlantStage::kFinished;
    transport_.wake();
  }
}

void PlantLogic::fail_if_a_needed_disturbance_was_refused() {
  // Lockstep integrates only with every disturbance the grant counts.
  std::uint32_t needed = disturbances_due(scenario_.disturbances, k_, h_);
  if (lockstep_ && gate_.grant()) needed = std::max(needed, gate_.grant()->disturbances_issued);
  std::optional<std::string> refusal = disturbance_intake_.ledger().blocking_refusal(needed);
  if (refusal) *refusal = fmt::format("{}; the run cannot go on without it (step {} waits for it)", *refusal, k_);
  if (const auto given_up = needed_refusal_.check(refusal)) {
    throw std::runtime_error(fmt::format("plant: {}: stopping the run", *given_up));
  }
}

void PlantLogic::lockstep_turn() {
  fail_if_peer_failed();
  fail_if_a_needed_disturbance_was_refused();
  recorder_.watch(k_);
  recorder_.note_lag(held_at_the_window());
  const std::string waiting = paused_for();
  // Without the supervisor the run cannot end: stop where it left us (at
  // the last step it granted, or paused, where no one else can resume it).
  const bool held_by_grant = answered(k_) && !gate_.covered(k_ + 1);
  if (const auto gone = transport_.peers().lost({dds::Role::kSupervisor});
      gone && (held_by_grant || !waiting.empty())) {
    throw std::runtime_error(fmt::format("plant: {}: stopped at step {}, {}", *gone, k_,
                                         held_by_grant ? "the last step it granted" : "paused waiting for " + waiting));
  }
  watch_lost_vehicles();
  if (say_whether_paused(paused_)) advance();  // a recorder that came back may let the run go on
}

void PlantLogic::watch_lost_vehicles() {
  const bool expired = transport_.now() >= rejoin_deadline_;
  bool any_lost = recorder_.away() || recorder_.behind();
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicle(id);
    // A rejoining agent that never answers holds the run as a lost vehicle
    // does: within the same bound.
    if (!roster_.lost(id) && !v.rejoining) continue;
    any_lost = true;
    if (!expired) continue;
    if (roster_.lost(id)) {
      throw dds::WatchdogExpired(
          fmt::format("plant: vehicle {} was lost at step {} and no agent rejoined within "
                      "{} s (--rejoin-timeout)",
                      id, v.lost_at_step, options_.rejoin_timeout));
    }
    throw dds::WatchdogExpired(fmt::format(
        "plant: vehicle {}'s agent {} took it over at step {} but has not answered state {} within {} s "
        "(--rejoin-timeout)",
        id, roster_.owner(id) ? roster_.owner(id)->origin : std::string("?"), k_, k_, options_.rejoin_timeout));
  }
  recorder_.fail_if_waited_out(k_, expired);
  if (!any_lost) {
    rejoin_deadline_ = transport_.now() + std::chrono::duration_cast<PlantTransport::Clock::duration>(
                                              std::chrono::duration<double>(options_.rejoin_timeout));
  }
  // A rejoining agent needs the current state again (it missed it); the
  // other agent ignores a state it has answered.
  const bool resend = std::any_of(vehicles_.begin(), vehicles_.end(), [](const Vehicle& v) { return v.rejoining; });
  if (resend && transport_.agents_matched()) transport_.publish_state(last_state_);
}

bool PlantLogic::held_at_the_window() const {
  return recorder_.recording() && !recorder_.away() && answered(k_) && gate_.covered(k_ + 1) &&
         !gate_.recording_allows(k_ + 1);
}

std::string PlantLogic::paused_for() const {
  std::vector<std::string> waiting;
  for (int id = 1; id <= kVehicles; ++id) {
    if (roster_.lost(id) || vehicle(id).rejoining) {
      waiting.push_back(fmt::format("vehicle {} ({})", id, roster_.lost(id) ? "no agent" : "agent rejoining"));
    }
  }
  for (std::string& recorder : recorder_.paused_for()) waiting.push_back(std::move(recorder));
  return fmt::format("{}", fmt::join(waiting, ", "));
}

bool PlantLogic::say_whether_paused(std::string& said) {
  const std::string waiting = paused_for();
  if (waiting == said) return false;
  transport_.publish_status(!waiting.empty() ? dds::Phase::kPaused : dds::Phase::kRunning, k_,
                            !waiting.empty() ? fmt::format("paused at step {}: waiting for {}", k_, waiting)
                                             : fmt::format("resumed at step {}", k_));
  said = waiting;
  return true;
}

void PlantLogic::fail_if_the_run_cannot_go_on(std::int64_t k) const {
  fail_if_peer_failed();
  if (const auto gone = transport_.peers().lost({dds::Role::kSupervisor})) {  // no more events: the run cannot go on
    throw std::runtime_error(fmt::format("plant: {}: stopped at step {}", *gone, k));
  }
}

void PlantLogic::watch_realtime() {
  fail_if_a_needed_disturbance_was_refused();
  recorder_.watch(k_);
}

void PlantLogic::deadline_reached(std::int64_t k, double lateness) {
  lateness_ = lateness;
  step_lateness_.add(lateness_);
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicle(id);
    if (v.command.step < k) ++deadline_misses_;
    const std::int64_t age = k - v.command.step;
    if (!roster_.lost(id) && !v.rejoining && static_cast<double>(age) * h_ > step_timeout_) {
      throw std::runtime_error(
          fmt::format("plant: vehicle {}'s newest command is for step {}, {} steps ({:.3f} s) "
                      "old at step {}: more than the step timeout of {} s",
                      id, v.command.step, age, static_cast<double>(age) * h_, k, step_timeout_));
    }
  }
}

void PlantLogic::step_realtime() {
  integrate(k_);
  if (!fault_) publish_state(++k_);
}

void PlantLogic::finish_realtime() {
  publish_epilogue();
  stage_ = PlantStage::kFinished;
}

dds::PlantSample PlantLogic::sample(std::int64_t k, const std::array<dds::HeldCommand, kVehicles>& held,
                                    std::uint32_t flags) const {
  dds::PlantSample s;
  s.step = k;
  s.t = plant_.time();
  s.x = plant_.state();
  s.tension = plant_.tensions();
  s.residual = plant_.residual();
  s.lateness = lateness_;
  s.held = held;
  s.rejected_commands = rejected_commands_;
  s.cables = plant_.cables();
  const bool slack = !(s.cables.taut[0] && s.cables.taut[1]);
  s.flags = flags | (slack ? dds::kStateSlack : 0u);
  return s;
}

void PlantLogic::publish_state(std::int64_t k) {
  publish(sample(k, applied_, k == last_step_ ? dds::kStateFinal : 0u));
  const std::int64_t every = lockstep_ ? kProgressEveryLockstep : kProgressEveryRealtime;
  if (k % every == 0 || k == last_step_) publish_progress(k);
}

void PlantLogic::publish_progress(std::int64_t k) {
  if (k == progress_reported_) return;
  progress_reported_ = k;
  transport_.publish_progress(dds::Progress{k, static_cast<double>(k) * h_, recorder_.incarnation()});
}

void PlantLogic::publish(const dds::PlantSample& sample) {
  // State k closes row k-1; the epilogue closes row k.
  rows_closed_ = std::max(rows_closed_, (sample.flags & dds::kStateEpilogue) != 0 ? sample.step + 1 : sample.step);
  last_state_ = sample;
  transport_.publish_state(last_state_);
  if (recording_.add(last_state_, transport_.now())) transport_.wake();
  if (!recorder_.recording()) recording_.acknowledge(rows_closed_);  // nobody to keep them for
}

std::array<dds::HeldCommand, kVehicles> PlantLogic::hold() const {
  const std::int64_t now = transport_.wall_clock_ns();
  std::array<dds::HeldCommand, kVehicles> out;
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicle(id);
    out[static_cast<size_t>(id - 1)] =
        dds::HeldCommand{v.command.step, seconds_between(v.received, now), v.command.command};
  }
  return out;
}

void PlantLogic::integrate(std::int64_t k) {
  applied_ = hold();
  for (const std::uint32_t sequence : disturbances_.starting(k, h_)) {
    transport_.report_applied(dds::ReportKind::kDisturbance, sequence, k);
  }
  const Loads disturbance = disturbances_.over_step(k, h_, plant_.state().n());
  const StepDiagnostics& step = plant_.step(disturbance, {applied_[0].command.thrust, applied_[1].command.thrust});
  fault_ = check_physics(plant_.state(), step, plant_.time());
  if (!fault_) return;
  // The state after the step is not valid physics: publish it flagged so that
  // the recorder can close the row of step k, and stop.
  stage_ = PlantStage::kFaulted;
  publish(sample(k + 1, applied_, dds::kStateFault));
  incident(dds::IncidentKind::kFault, 0, 0.0, fault_->message);
}

void PlantLogic::publish_epilogue() {
  publish(sample(k_, hold(), dds::kStateEpilogue));
  recording_.close();
}

}  // namespace barsim::plant
