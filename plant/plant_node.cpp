#include "plant/plant_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "runtime/run_close.hpp"

namespace barsim::plant {
namespace {

using Roster = dds::VehicleRoster;

// Steps between progress reports. The supervisor grants on them, half a
// horizon ahead (500 steps by default at 100 Hz), and barsim run prints
// them. A lockstep run reaches 20,000 steps/s, where a report every 50 steps
// would be 400 reports a second, each woken for and acknowledged by the loop's
// threads (docs/performance.md, "Lockstep at the exchange's limit").
constexpr std::int64_t kProgressEveryLockstep = 250;
constexpr std::int64_t kProgressEveryRealtime = 50;
constexpr double kResendPeriod = 0.5;             // [s] a rejoining agent gets the current state again this often
constexpr std::uint32_t kRejectionsPrinted = 10;  // then every 100th
constexpr auto kRecorderLagBeforePause = std::chrono::seconds(1);

double seconds_between(std::int64_t from, std::int64_t to) { return static_cast<double>(to - from) * 1e-9; }

}  // namespace

PlantNode::PlantNode(const dds::NodeOptions& options, const PlantOptions& plant_options, dds::ShutdownSignals& signals)
    : options_(options),
      plant_options_(plant_options),
      scenario_(dds::load_node_scenario(options)),
      h_(scenario_.simulation.control_period),
      h_ns_(std::llround(h_ * 1e9)),
      recorder_silence_(std::chrono::duration_cast<dds::TrajectoryBatcher::Buffer::Clock::duration>(
          std::chrono::duration<double>(2.0 * options.liveliness_lease))),
      last_step_(scenario_.simulation.steps()),
      lockstep_(options.clock == dds::ClockMode::kLockstep),
      node_(options, signals, dds::Role::kPlant, 0, "plant"),
      states_(node_.participant(), dds::kStateTopic),
      trajectory_(node_.participant(), plant_options.recording_buffer),
      progress_(node_.participant(), dds::kProgressTopic),
      assignments_(node_.participant(), dds::kAssignmentTopic),
      incidents_(node_.participant(), dds::kIncidentTopic),
      reports_(node_),
      admission_(scenario_.model, options.clock, plant_options.max_thrust_factor),
      plant_(scenario_.model, scenario_.simulation.plant(), initial_state(scenario_).x),
      disturbance_intake_("disturbance", scenario_.disturbances, scenario_.simulation.duration),
      gate_(disturbance_intake_.ledger(), static_cast<std::int64_t>(trajectory_.buffer().capacity() / 2)) {
  using Wake = dds::Node::Wake;
  for (int id = 1; id <= kVehicles; ++id) {
    commands_[static_cast<size_t>(id - 1)] = &node_.subscribe(
        dds::command_topic(id), [this, id](const auto& m, const auto& info) { on_command(m, info, id); },
        {.wake = Wake::kListener});
  }
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { gate_.set_grant(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kDisturbanceTopic, [this](const auto& m, const auto&) { on_disturbance(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kRecordedTopic, [this](const auto& m, const auto&) { on_recorded(m); },
                  {.wake = Wake::kListener});
  node_.on_status([this](const auto& m, const auto& info) { on_status(m, info); });
  node_.set_reaction([this] {
    if (lockstep_ && stepping_) {
      advance();
    } else {
      node_.notify();  // the node's thread waits for this data (the first grant, realtime commands)
    }
  });
}

void PlantNode::reject(const std::string& reason, std::int64_t step) {
  ++rejected_commands_;
  const std::string kind = reason.substr(0, reason.find(':'));
  const std::uint32_t n = ++rejection_reasons_[kind];
  if (n <= kRejectionsPrinted || n % 100 == 0) {
    fmt::print(stderr, "plant: rejected a command ({} so far): {}\n", rejected_commands_, reason);
  }
  reports_.rejected(dds::ReportKind::kCommand, 0, step, reason);
}

void PlantNode::on_command(const dds::CommandSample& c, const dds::SampleInfo& info, int topic_vehicle) {
  // The policy (docs/reliability.md): a rejected command is dropped and
  // counted; the plant keeps waiting for a valid one (lockstep, up to the
  // step timeout) or holds the previous one (realtime).
  std::optional<std::int64_t> newest;  // of the vehicle's current agent
  if (c.vehicle_id >= 1 && c.vehicle_id <= kVehicles) {
    const Vehicle& held = vehicles_[static_cast<size_t>(c.vehicle_id - 1)];
    if (held.valid) newest = held.command.step;
  }
  if (const auto reason = admission_.reason_to_reject(c, topic_vehicle, roster_, k_, newest))
    return reject(*reason, k_);
  Vehicle& v = vehicles_[static_cast<size_t>(c.vehicle_id - 1)];
  v.command = c;
  v.received = info.source_time_ns;
  v.valid = true;
  // The agent given the vehicle back answered a state sent since. Not its
  // answer to state k itself: an agent that was frozen may answer the state
  // it held before it hears that it lost the vehicle and got it back (its
  // status, heard again when it was discovered again, gave it back), and
  // the plant's state writer may not have matched its reader again yet
  // (seen on Fast DDS: state k+1 never reached it and the run stalled).
  if (c.step > v.rejoined_at_step) v.rejoining = false;
}

void PlantNode::on_disturbance(const DisturbanceEvent& e) {
  const std::optional<std::string> problem = disturbance_intake_.admit(e);
  if (!problem) return disturbances_.add(e);
  ++rejected_disturbances_;
  fmt::print(stderr, "plant: rejected disturbance {} (t = {} s): {}\n", e.sequence, e.time, *problem);
  reports_.rejected(dds::ReportKind::kDisturbance, e.sequence, k_, *problem);
}

void PlantNode::on_recorded(const dds::Recorded& m) {
  if (recorder_.incarnation && m.incarnation != *recorder_.incarnation) return;  // not the run's recorder
  trajectory_.buffer().acknowledge(m.rows);
  gate_.set_recorded(trajectory_.buffer().acknowledged());
}

void PlantNode::incident(dds::IncidentKind kind, int vehicle, double latency, const std::string& message) {
  incidents_.write(dds::Incident{k_, plant_.time(), kind, vehicle, latency, message, k_});
  fmt::print(stderr, "plant: {}\n", message);
}

void PlantNode::vehicle_lost(int id, const Roster::Agent& agent) {
  Vehicle& v = vehicles_[static_cast<size_t>(id - 1)];
  v.rejoining = false;
  v.lost_at_step = k_;
  v.last_agent = agent.origin;
  const double latency = v.valid ? seconds_between(v.received, dds::wall_clock_ns()) : 0.0;
  const bool hold = plant_options_.on_vehicle_loss == PlantOptions::LossPolicy::kHold;
  const std::string what = finished_   ? "after the last step, before it reported the end of its part"
                           : lockstep_ ? fmt::format("paused at step {}, waiting up to {} s for an agent to rejoin", k_,
                                                     plant_options_.rejoin_timeout)
                           : hold      ? "holding its last command"
                                       : "aborting the run (--on-vehicle-loss abort)";
  incident(dds::IncidentKind::kLost, id, latency,
           fmt::format("vehicle {} lost at step {}: agent {}'s liveliness lapsed, detected {:.3f} s after its last "
                       "command; {}",
                       id, k_, agent.origin, latency, what));
  if (!lockstep_ && !hold && !finished_) {
    throw std::runtime_error(
        fmt::format("plant: vehicle {}'s agent {} was lost at step {} (detected {:.3f} s after "
                    "its last command)",
                    id, agent.origin, k_, latency));
  }
}

void PlantNode::apply(const std::vector<Roster::Event>& events) {
  for (const Roster::Event& e : events) {
    Vehicle& v = vehicles_[static_cast<size_t>(e.vehicle - 1)];
    switch (e.change) {
      case Roster::Change::kAssigned:
      case Roster::Change::kRejoined:
        assignments_.write(dds::Assignment{e.vehicle, e.agent.incarnation, e.agent.origin, roster_.epoch(e.vehicle)});
        if (e.change == Roster::Change::kRejoined) {
          v.valid = false;  // the agent answers state k again, from the onboard state the plant holds
          v.rejoining = true;
          v.rejoined_at_step = k_;
          incident(dds::IncidentKind::kRejoined, e.vehicle, 0.0,
                   fmt::format("vehicle {} rejoined at step {}: agent {} took it over", e.vehicle, k_, e.agent.origin));
        }
        break;
      case Roster::Change::kLost:
        assignments_.write(dds::Assignment{e.vehicle, 0, "", roster_.epoch(e.vehicle)});
        vehicle_lost(e.vehicle, e.agent);
        break;
      case Roster::Change::kRefused:
        incident(dds::IncidentKind::kRefused, e.vehicle, 0.0,
                 fmt::format("refused agent {} for vehicle {}: it is flown by agent {}", e.agent.origin, e.vehicle,
                             e.owner ? e.owner->origin : std::string("another agent")));
        break;
    }
  }
}

void PlantNode::on_status(const dds::StatusMessage& m, const dds::SampleInfo& info) {
  if (m.role != dds::Role::kAgent || m.id < 1 || m.id > kVehicles) return;
  if (info.valid_data && dds::terminal(m.phase)) agents_ended_.insert(m.incarnation);
  if (!info.alive) {
    // A process's status instance went not-alive (its own sample, or on a
    // status still unread): it left; lost if it flew its vehicle unfinished.
    const dds::PeerStatus* peer = node_.peers().find(dds::Role::kAgent, m.id);
    const bool finished = peer != nullptr && peer->incarnation == m.incarnation && dds::terminal(peer->phase);
    return apply(roster_.left(m.id, m.incarnation, finished));
  }
  // After the last step there is nothing left to fly: no vehicle changes hands.
  if (!finished_ && (m.phase == dds::Phase::kReady || m.phase == dds::Phase::kRunning)) {
    apply(roster_.ready(m.id, Roster::Agent{m.incarnation, m.origin}));
  }
}

std::string PlantNode::missing_vehicles() const {
  std::vector<std::string> missing;
  for (int id = 1; id <= kVehicles; ++id) {
    if (!roster_.owner(id)) missing.push_back(fmt::format("vehicle {}", id));
  }
  return fmt::format("{}", fmt::join(missing, ", "));
}

void PlantNode::fail_if_peer_failed() const { node_.peers().throw_if_ended("plant"); }

void PlantNode::fail_if_a_needed_disturbance_was_refused() {
  // Lockstep integrates only with every disturbance the grant counts.
  std::uint32_t needed = disturbances_due(scenario_.disturbances, k_, h_);
  if (lockstep_ && gate_.grant()) needed = std::max(needed, gate_.grant()->disturbances_issued);
  std::optional<std::string> refusal = disturbance_intake_.ledger().blocking_refusal(needed);
  if (refusal) *refusal = fmt::format("{}; the run cannot go on without it (step {} waits for it)", *refusal, k_);
  if (const auto given_up = needed_refusal_.check(refusal)) {
    throw std::runtime_error(fmt::format("plant: {}: stopping the run", *given_up));
  }
}

void PlantNode::start() {
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for vehicles 1, 2 and the supervisor's run info");
  std::string waiting_for;
  dds::Watchdog watchdog(options_.startup_timeout);
  for (;;) {
    fail_if_peer_failed();
    run_ = node_.run_info();
    std::string missing = missing_vehicles();
    if (!run_) missing += missing.empty() ? "the supervisor's run info" : ", the supervisor's run info";
    if (missing.empty()) break;
    if (missing != waiting_for) {
      waiting_for = missing;
      fmt::print(stderr, "plant: waiting for {}\n", waiting_for);
      node_.publish_status(dds::Phase::kStarting, 0, "waiting for " + waiting_for);
    }
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted while starting");
    if (watchdog.expired()) {
      throw dds::WatchdogExpired(fmt::format("plant: still waiting for {} after {} s (startup timeout)", waiting_for,
                                             options_.startup_timeout));
    }
    node_.pump(std::min(1.0, watchdog.remaining()));
  }
  dds::check_run_info(*run_, scenario_, options_.clock, "plant");
  recording_ = run_->recorder;
  gate_.set_recording(recording_);
  node_.wait_for_match(states_.writer(), 2, "the agents' state readers", options_.startup_timeout);
  for (int id = 1; id <= kVehicles; ++id) {
    node_.wait_for_match(*commands_[static_cast<size_t>(id - 1)], 1,
                         fmt::format("agent {}'s command writer ({})", id, dds::command_topic(id).name),
                         options_.startup_timeout);
  }
  if (recording_) {
    node_.wait_for_match(trajectory_.writer(), 1, "the recorder's trajectory reader", options_.startup_timeout);
  }
  fail_if_peer_failed();
  fmt::print(stderr, "plant: vehicles 1 ({}) and 2 ({}) present; {} run of {} steps (run {})\n",
             roster_.owner(1)->origin, roster_.owner(2)->origin, dds::clock_name(options_.clock), last_step_,
             node_.run_id());
  node_.publish_status(dds::Phase::kReady, 0, "ready");
  node_.publish_status(dds::Phase::kRunning, 0, "running");
}

dds::LockstepGate::Answers PlantNode::answers() const {
  dds::LockstepGate::Answers a;
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicles_[static_cast<size_t>(id - 1)];
    if (v.valid && roster_.owner(id)) a[static_cast<size_t>(id - 1)] = v.command.step;
  }
  return a;
}

bool PlantNode::answered(std::int64_t k) const { return dds::LockstepGate::answered(k, answers()); }

bool PlantNode::streams_matched() const {
  return states_.writer().matched() >= 2 &&
         std::all_of(commands_.begin(), commands_.end(), [](const dds::Reader* r) { return r->matched() >= 1; });
}

void PlantNode::wait_for_grant(std::int64_t k, double timeout) {
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        return gate_.covered(k);
      },
      timeout, [&] { return stall_reason(k - 1, timeout); });
}

std::string PlantNode::stall_reason(std::int64_t k, double bound) const {
  return gate_.stall_reason(k, answers(), bound);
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
  if (!stepping_ || finished_ || fault_) return;
  while (k_ < last_step_ && gate_.open(k_, answers())) {
    integrate(k_);
    if (fault_) return node_.notify();
    publish_state(++k_);
  }
  if (k_ < last_step_ && answered(k_)) publish_progress(k_);  // held up by the grant: say where we are
  if (k_ == last_step_ && answered(k_)) {
    publish_epilogue();
    finished_ = true;
    node_.notify();
  }
}

void PlantNode::watch_lost_vehicles(dds::Watchdog& rejoin) {
  bool any_lost = recorder_.away || recorder_behind();
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicles_[static_cast<size_t>(id - 1)];
    // A rejoining agent that never answers holds the run as a lost vehicle
    // does: within the same bound.
    if (!roster_.lost(id) && !v.rejoining) continue;
    any_lost = true;
    if (!rejoin.expired()) continue;
    if (roster_.lost(id)) {
      throw dds::WatchdogExpired(
          fmt::format("plant: vehicle {} was lost at step {} and no agent rejoined within "
                      "{} s (--rejoin-timeout)",
                      id, v.lost_at_step, rejoin.bound()));
    }
    throw dds::WatchdogExpired(
        fmt::format("plant: vehicle {}'s agent {} took it over at step {} but has not answered state {} within {} s "
                    "(--rejoin-timeout)",
                    id, roster_.owner(id) ? roster_.owner(id)->origin : std::string("?"), k_, k_, rejoin.bound()));
  }
  if (recorder_.away && rejoin.expired()) {
    throw dds::WatchdogExpired(
        fmt::format("plant: the recorder was lost at step {} and did not come back within {} s "
                    "(--rejoin-timeout): rows from {} on are not recorded",
                    recorder_.away_at_step, rejoin.bound(), trajectory_.buffer().acknowledged()));
  }
  if (recorder_behind() && rejoin.expired()) {
    throw dds::WatchdogExpired(
        fmt::format("plant: the recorder confirmed no row after {} within {} s "
                    "(--rejoin-timeout), and the run waits for it at step {}",
                    trajectory_.buffer().acknowledged() - 1, rejoin.bound(), k_));
  }
  if (!any_lost) rejoin.restart();
  // A rejoining agent needs the current state again (it missed it); the
  // other agent ignores a state it has answered.
  const bool resend = std::any_of(vehicles_.begin(), vehicles_.end(), [](const Vehicle& v) { return v.rejoining; });
  if (resend && streams_matched()) states_.write(last_state_);
}

void PlantNode::watch_recorder() {
  if (!recording_) return;
  const dds::PeerStatus* r = node_.peers().find(dds::Role::kRecorder, 0);
  if (r == nullptr) return;
  if (!recorder_.incarnation) recorder_.incarnation = r->incarnation;
  if (r->incarnation != *recorder_.incarnation) {
    throw std::runtime_error(
        fmt::format("plant: the recorder was replaced by {} at step {}: a run keeps one recorder "
                    "(the rows before {} are in the first one's directory)",
                    r->origin, k_, trajectory_.buffer().acknowledged()));
  }
  const auto kept = [&] {
    return fmt::format("keeping the rows from {} for it (at most {} states)", trajectory_.buffer().acknowledged(),
                       trajectory_.buffer().capacity());
  };
  // Away once its status lapses; back once its status is, or once it
  // confirms rows again (its status may come back later).
  const bool lapsed = r->phase == dds::Phase::kLost;
  const bool new_lapse = lapsed && !recorder_.lapsed;
  recorder_.lapsed = lapsed;
  const bool heard = !lapsed || trajectory_.buffer().acknowledged() > recorder_.confirmed_when_lost;
  if (new_lapse && !recorder_.away) {
    recorder_.away = true;
    recorder_.away_at_step = k_;
    recorder_.confirmed_when_lost = trajectory_.buffer().acknowledged();
    incident(dds::IncidentKind::kLost, 0, 0.0,
             fmt::format("the recorder {} was lost at step {}: its liveliness lapsed; {}{}", r->origin, k_, kept(),
                         lockstep_ ? fmt::format(", paused for up to {} s", plant_options_.rejoin_timeout) : ""));
  } else if (heard && recorder_.away && trajectory_.writer().matched() >= 1) {
    recorder_.away = false;
    report_lost_rows();
    trajectory_.buffer().resend();
    incident(dds::IncidentKind::kRejoined, 0, 0.0,
             fmt::format("the recorder {} is back at step {}: sending it the rows from {} again", r->origin, k_,
                         trajectory_.buffer().acknowledged()));
  }
  if (!recorder_.away) resend_unconfirmed_rows();
}

void PlantNode::resend_unconfirmed_rows() {
  // A lapse the plant saw is handled above; one it did not see (the
  // recorder's reader dropped and matched again between two looks at its
  // status) shows only as confirmations that stop. Twice the lease: a lapse
  // that does show has been seen by then.
  auto& buffer = trajectory_.buffer();
  const auto silent = buffer.resend_if_unconfirmed(std::chrono::steady_clock::now(), recorder_silence_);
  if (!silent) return;
  fmt::print(stderr,
             "plant: the recorder confirmed no row after {} for {:.1f} s, at step {}: sending it the rows "
             "from {} again\n",
             buffer.acknowledged() - 1, std::chrono::duration<double>(*silent).count(), k_, buffer.acknowledged());
}

void PlantNode::note_recorder_lag() {
  // Held at the recording window: the recorder is alive but behind (a slow
  // disk). Called a pause only after a second, so that a recorder that keeps
  // up just behind the window does not make the status flap.
  const bool held =
      recording_ && !recorder_.away && answered(k_) && gate_.covered(k_ + 1) && !gate_.recording_allows(k_ + 1);
  if (!held) {
    recorder_.held_since.reset();
  } else if (!recorder_.held_since) {
    recorder_.held_since = std::chrono::steady_clock::now();
  }
}

bool PlantNode::recorder_behind() const {
  return recorder_.held_since && std::chrono::steady_clock::now() - *recorder_.held_since > kRecorderLagBeforePause;
}

std::string PlantNode::paused_for() const {
  std::vector<std::string> waiting;
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicles_[static_cast<size_t>(id - 1)];
    if (roster_.lost(id) || v.rejoining) {
      waiting.push_back(fmt::format("vehicle {} ({})", id, roster_.lost(id) ? "no agent" : "agent rejoining"));
    }
  }
  if (recorder_.away) waiting.emplace_back("the recorder");
  if (recorder_behind()) {
    waiting.push_back(
        fmt::format("the recorder (it confirmed the rows up to {})", trajectory_.buffer().acknowledged() - 1));
  }
  return fmt::format("{}", fmt::join(waiting, ", "));
}

bool PlantNode::say_whether_paused(std::string& said) {
  const std::string waiting = paused_for();
  if (waiting == said) return false;
  node_.publish_status(!waiting.empty() ? dds::Phase::kPaused : dds::Phase::kRunning, k_,
                       !waiting.empty() ? fmt::format("paused at step {}: waiting for {}", k_, waiting)
                                        : fmt::format("resumed at step {}", k_));
  said = waiting;
  return true;
}

void PlantNode::follow_lockstep() {
  // Publishing state k needs a grant covering k; integrating step k needs one
  // covering k+1, so that every disturbance overlapping [t_k, t_k+1] has been
  // issued and received. advance() does both as the data comes in.
  wait_for_grant(0, options_.startup_timeout);
  publish_state(0);
  stepping_ = true;
  advance();
  struct Turn {
    PlantNode& p;
    dds::Watchdog rejoin;
    std::string paused;  ///< what the run waits for, as last published; empty while it runs
    bool done() const { return p.finished_ || p.fault_; }
    void before_pump() {
      p.fail_if_peer_failed();
      p.fail_if_a_needed_disturbance_was_refused();
      p.watch_recorder();
      p.note_recorder_lag();
      const std::string waiting = p.paused_for();
      // Without the supervisor the run cannot end: stop where it left us (at
      // the last step it granted, or paused, where no one else can resume it).
      const bool held_by_grant = p.answered(p.k_) && !p.gate_.covered(p.k_ + 1);
      if (const auto gone = p.node_.peers().lost({dds::Role::kSupervisor});
          gone && (held_by_grant || !waiting.empty())) {
        throw std::runtime_error(
            fmt::format("plant: {}: stopped at step {}, {}", *gone, p.k_,
                        held_by_grant ? "the last step it granted" : "paused waiting for " + waiting));
      }
      p.watch_lost_vehicles(rejoin);
      if (p.say_whether_paused(paused)) p.advance();  // a recorder that came back may let the run go on
    }
    std::int64_t progress() const { return p.k_; }
    bool held() const { return !paused.empty(); }
    std::string stall(double bound) const { return p.stall_reason(p.k_, bound); }
    void after_pump() { p.write_trajectory(); }
  } turn{*this, dds::Watchdog(plant_options_.rejoin_timeout), ""};
  dds::follow(node_, {options_.startup_timeout, options_.step_timeout, kResendPeriod}, turn);
  write_trajectory();
}

void PlantNode::run_realtime() {
  publish_state(0);
  for (k_ = 0; k_ < last_step_ && !fault_;) {
    wait_for_deadline(k_);
    integrate(k_);
    if (fault_) break;
    publish_state(++k_);
    write_trajectory();
  }
  if (fault_) return;
  wait_for_deadline(last_step_);
  publish_epilogue();
  finished_ = true;
  write_trajectory();
}

void PlantNode::wait_for_deadline(std::int64_t k) {
  // Realtime: step k is integrated at start + (k+1) h with whatever commands
  // arrived by then (zero-order hold). The deadlines are absolute, on
  // CLOCK_MONOTONIC: a late step never shifts the ones after it.
  if (k == 0) {
    wait_for_commands(0);
    start_ns_ = dds::Pacer::now_ns();
  }
  const std::int64_t deadline = start_ns_ + (k + 1) * h_ns_;
  // The node's own work (peers, failures, the recorder) until shortly before
  // the deadline, at least once a step; then the pacer's sleep and spin.
  const std::int64_t stop_pumping = dds::Pacer::end_of_waits(deadline, h_ns_);
  do {
    fail_if_peer_failed();
    if (const auto gone = node_.peers().lost({dds::Role::kSupervisor})) {  // no more events: the run cannot go on
      throw std::runtime_error(fmt::format("plant: {}: stopped at step {}", *gone, k));
    }
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted");
    fail_if_a_needed_disturbance_was_refused();
    watch_recorder();
    if (const std::int64_t left = stop_pumping - dds::Pacer::now_ns(); left > 0) {
      node_.pump(static_cast<double>(left) * 1e-9);
    }
  } while (dds::Pacer::now_ns() < stop_pumping);
  lateness_ = static_cast<double>(pacer_.wait_until(deadline)) * 1e-9;
  step_lateness_.add(lateness_);
  // Commands that came during the pacer's sleep and spin: their listener
  // could not take them while this thread held the node's lock, and they
  // arrived by the deadline, so they count for this step.
  for (const dds::Reader* commands : commands_) node_.take_now(*commands);
  for (int id = 1; id <= kVehicles; ++id) {
    const Vehicle& v = vehicles_[static_cast<size_t>(id - 1)];
    if (v.command.step < k) ++deadline_misses_;
    const std::int64_t age = k - v.command.step;
    if (!roster_.lost(id) && !v.rejoining && static_cast<double>(age) * h_ > options_.step_timeout) {
      throw std::runtime_error(
          fmt::format("plant: vehicle {}'s newest command is for step {}, {} steps ({:.3f} s) "
                      "old at step {}: more than the step timeout of {} s",
                      id, v.command.step, age, static_cast<double>(age) * h_, k, options_.step_timeout));
    }
  }
}

dds::PlantSample PlantNode::sample(std::int64_t k, const std::array<dds::HeldCommand, kVehicles>& held,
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
  s.flags = flags;
  return s;
}

void PlantNode::publish_state(std::int64_t k) {
  publish(sample(k, applied_, k == last_step_ ? dds::kStateFinal : 0u));
  const std::int64_t every = lockstep_ ? kProgressEveryLockstep : kProgressEveryRealtime;
  if (k % every == 0 || k == last_step_) publish_progress(k);
}

void PlantNode::publish_progress(std::int64_t k) {
  if (k == progress_reported_) return;
  progress_reported_ = k;
  progress_.write(dds::Progress{k, static_cast<double>(k) * h_});
}

void PlantNode::publish(const dds::PlantSample& sample) {
  state_published_ = true;
  // State k closes row k-1; the epilogue closes row k.
  rows_closed_ = std::max(rows_closed_, (sample.flags & dds::kStateEpilogue) != 0 ? sample.step + 1 : sample.step);
  last_state_ = sample;
  states_.write(last_state_);
  if (trajectory_.add(last_state_)) node_.notify();
  if (!recording_) trajectory_.buffer().acknowledge(rows_closed_);  // nobody to keep them for
}

void PlantNode::write_trajectory() {
  if (!trajectory_.buffer().has_unsent()) return;
  const auto batches = trajectory_.buffer().take_unsent();
  node_.unlocked([&] {
    for (const auto& batch : batches) trajectory_.write(*batch);
    return true;
  });
}

void PlantNode::report_lost_rows() {
  // The recorder learns which states will never come, so that it records
  // the rest (and says which rows are missing) instead of waiting for them:
  // when it is back (the ranges are final for that absence) and at the end.
  const std::vector<dds::StepRange>& lost = trajectory_.buffer().lost();
  if (lost.empty() || (lost.size() == lost_reported_ && lost.back().last == last_lost_reported_)) return;
  for (size_t k = lost_reported_ == 0 ? 0 : lost_reported_ - 1; k < lost.size(); ++k) {
    const dds::StepRange& r = lost[k];
    const std::string message = fmt::format(
        "the recorder was away longer than the {} states the plant keeps (--recording-buffer): states {} "
        "to {} were dropped before it confirmed them; the rows that need them are lost",
        trajectory_.buffer().capacity(), r.first, r.last);
    incidents_.write(dds::Incident{r.first, static_cast<double>(r.first) * h_, dds::IncidentKind::kRowsLost, 0, 0.0,
                                   message, r.last});
    fmt::print(stderr, "plant: {}\n", message);
  }
  lost_reported_ = lost.size();
  last_lost_reported_ = lost.back().last;
}

std::array<dds::HeldCommand, kVehicles> PlantNode::hold() const {
  const std::int64_t now = dds::wall_clock_ns();
  std::array<dds::HeldCommand, kVehicles> out;
  for (size_t j = 0; j < kVehicles; ++j) {
    const Vehicle& v = vehicles_[j];
    out[j] = dds::HeldCommand{v.command.step, seconds_between(v.received, now), v.command.command};
  }
  return out;
}

void PlantNode::integrate(std::int64_t k) {
  applied_ = hold();
  for (const std::uint32_t sequence : disturbances_.starting(k, h_)) {
    reports_.applied(dds::ReportKind::kDisturbance, sequence, k);
  }
  const Loads disturbance = disturbances_.over_step(k, h_, plant_.state().n());
  const StepDiagnostics& step =
      plant_.step(with_thrust(disturbance, {applied_[0].command.thrust, applied_[1].command.thrust}));
  fault_ = check_physics(plant_.state(), step, plant_.time());
  if (!fault_) return;
  // The state after the step is not valid physics: publish it flagged so that
  // the recorder can close the row of step k, and stop.
  publish(sample(k + 1, applied_, dds::kStateFault));
  incident(dds::IncidentKind::kFault, 0, 0.0, fault_->message);
}

void PlantNode::publish_epilogue() {
  epilogue_published_ = true;
  publish(sample(k_, hold(), dds::kStateEpilogue));
  trajectory_.buffer().close();
}

std::optional<std::string> PlantNode::hand_over_the_recording(bool run_done) {
  // The recorder confirms what it holds (barsim/recorded); while it is away
  // (frozen, cut off) the plant waits for it to come back, then sends the
  // kept states again; not when the run failed anyway.
  // A recorder that failed (it saw the run end badly, perhaps while this
  // process was stopped) confirms nothing more: not waited for either.
  const auto& buffer = trajectory_.buffer();
  const auto confirmed = [&] { return buffer.acknowledged() >= rows_closed_; };
  const auto failed = [&] { return node_.peers().in_phase(dds::Role::kRecorder, 0, {dds::Phase::kFailed}); };
  dds::Watchdog stalled(options_.step_timeout);
  dds::Watchdog away(run_done ? plant_options_.rejoin_timeout : 0.0);
  std::int64_t seen = buffer.acknowledged();
  std::string paused;  ///< as said: PAUSED while the recorder is away, so that the others wait, not time out
  try {
    report_lost_rows();
    for (;;) {
      watch_recorder();  // first: a recorder that came back is noted (an incident) before it confirms the last row
      if (confirmed() || node_.shutdown_requested()) break;
      if (run_done) say_whether_paused(paused);
      write_trajectory();
      if (buffer.acknowledged() != seen || recorder_.away) {
        seen = buffer.acknowledged();
        stalled.restart();
      }
      if (!recorder_.away) away.restart();
      if (stalled.expired() || failed() || (recorder_.away && away.expired())) break;
      node_.pump(dds::Node::kPollPeriod);
    }
  } catch (const std::exception& e) {
    return fmt::format("handing over the recording failed: {}", e.what());
  }
  if (!buffer.lost().empty()) {
    return fmt::format(
        "the recording is not complete: the plant dropped states of steps {} to {} before the "
        "recorder confirmed them (it was away longer than the {} states the plant keeps, "
        "--recording-buffer)",
        buffer.lost().front().first, buffer.lost().back().last, buffer.capacity());
  }
  if (confirmed()) return std::nullopt;
  const std::string why = recorder_.away ? fmt::format(" and did not come back within {} s (--rejoin-timeout)",
                                                       plant_options_.rejoin_timeout)
                          : failed()     ? std::string(" and failed")
                                         : fmt::format(" and no more within {} s", options_.step_timeout);
  return fmt::format("the recorder confirmed rows 0 to {} of {}{}", buffer.acknowledged() - 1, rows_closed_, why);
}

std::optional<std::string> PlantNode::close_the_recording(dds::Phase phase) {
  if (recording_closed_) return std::nullopt;
  recording_closed_ = true;
  // A run that ends early still closes the row of its last state when that
  // state's commands are in (a physical fault closed it already).
  if (state_published_ && !epilogue_published_ && !fault_ && (!lockstep_ || answered(k_))) publish_epilogue();
  trajectory_.buffer().close();
  write_trajectory();
  if (!recording_ || phase == dds::Phase::kInterrupted) return std::nullopt;
  const std::optional<std::string> incomplete = hand_over_the_recording(phase == dds::Phase::kDone);
  if (incomplete) fmt::print(stderr, "plant: {}\n", *incomplete);
  return phase == dds::Phase::kDone ? incomplete : std::nullopt;  // a recording that is not complete is never a success
}

void PlantNode::wait_for_acknowledgements(bool states) {
  node_.unlocked([&] {
    return (!states || states_.writer().wait_for_acks(options_.step_timeout)) &&
           trajectory_.writer().wait_for_acks(options_.step_timeout);
  });
}

void PlantNode::on_start() {
  start();
  started_ = std::chrono::steady_clock::now();
}

void PlantNode::on_follow() {
  if (lockstep_) {
    follow_lockstep();
  } else {
    run_realtime();
  }
  if (fault_) throw dds::Stopped("plant: " + fault_->message, fault_->message);
}

std::string PlantNode::on_done() {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const std::string report = fmt::format(
      "done at step {} (t = {} s) in {:.3f} s wall: {:.0f} steps/s; {} commands and {} "
      "disturbances rejected; {} deadline misses{}",
      last_step_, plant_.time(), wall, static_cast<double>(last_step_) / wall, rejected_commands_,
      rejected_disturbances_, deadline_misses_,
      lockstep_ ? ""
                : fmt::format("; step lateness p99 {:.3f} ms, max {:.3f} ms", 1e3 * step_lateness_.quantile(0.99),
                              1e3 * step_lateness_.max()));
  fmt::print(stderr, "plant: {}\n", report);
  if (const auto incomplete = close_the_recording(dds::Phase::kDone)) throw std::runtime_error("plant: " + *incomplete);
  wait_for_the_agents();
  // The agents' acknowledgements matter only when the run completes (the
  // final state), and a dead agent would never give them.
  wait_for_acknowledgements(true);
  deliver_events();
  return report;
}

void PlantNode::wait_for_the_agents() {
  const auto lost_after_the_end = [&](int id) {
    const bool hold = !lockstep_ && plant_options_.on_vehicle_loss == PlantOptions::LossPolicy::kHold;
    if (!roster_.lost(id) || hold) return;  // realtime, holding: as a loss before the end
    const Vehicle& v = vehicles_[static_cast<size_t>(id - 1)];
    throw std::runtime_error(
        fmt::format("plant: vehicle {}'s agent {} was lost after the last step, before it reported the end of its part "
                    "(every row is recorded)",
                    id, v.last_agent));
  };
  const auto ended = [&](int id) {
    const auto& owner = roster_.owner(id);
    return !owner || agents_ended_.contains(owner->incarnation);
  };
  node_.wait_until(
      [&] {
        fail_if_peer_failed();
        for (int id = 1; id <= kVehicles; ++id) lost_after_the_end(id);
        return ended(1) && ended(2);
      },
      options_.step_timeout,
      [&] {
        const int id = ended(1) ? 2 : 1;
        return fmt::format("vehicle {}'s agent {} did not report the end of its part within {} s", id,
                           roster_.owner(id)->origin, options_.step_timeout);
      });
}

void PlantNode::deliver_events() {
  if (recorder_.away) return;  // a recorder away acknowledges nothing: the run has failed for it anyway
  reports_.deliver(options_.step_timeout);
  node_.unlocked([&] { return incidents_.writer().wait_for_acks(options_.step_timeout); });
}

void PlantNode::on_end(dds::Phase phase, const std::exception&) {
  close_the_recording(phase);
  wait_for_acknowledgements(false);
  deliver_events();
}

void PlantNode::run() {
  dds::drive(node_, *this, {dds::Departure::kAfterTheSupervisor, dds::Departure::kAfterTheSupervisor},
             options_.startup_timeout);
}

}  // namespace barsim::plant
