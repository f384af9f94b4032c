#include "plant/plant_node.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "runtime/process/run_close.hpp"

namespace barsim::plant {
namespace {

constexpr double kResendPeriod = 0.5;  // [s] a rejoining agent gets the current state again this often

PlantConfig plant_config(const dds::NodeOptions& options, const PlantOptions& plant) {
  return PlantConfig{plant, options.clock, options.step_timeout, options.liveliness_lease};
}

}  // namespace

PlantNode::PlantNode(const dds::NodeOptions& options, const PlantOptions& plant_options, dds::ShutdownSignals& signals)
    : options_(options),
      plant_options_(plant_options),
      scenario_(dds::load_node_scenario(options)),
      node_(options, signals, dds::Role::kPlant, 0, "plant"),
      transport_(node_, plant_options.recording_buffer),
      logic_(scenario_, plant_config(options, plant_options), transport_.recording(), transport_),
      h_ns_(std::llround(scenario_.simulation.control_period * 1e9)) {
  using Wake = dds::Node::Wake;
  std::array<const dds::Reader*, kVehicles> commands{};
  for (int id = 1; id <= kVehicles; ++id) {
    commands[static_cast<size_t>(id - 1)] = &node_.subscribe(
        dds::command_topic(id), [this, id](const auto& m, const auto& info) { logic_.on_command(m, info, id); },
        {.wake = Wake::kListener});
  }
  transport_.set_command_readers(commands);
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { logic_.on_grant(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kDisturbanceTopic, [this](const auto& m, const auto&) { logic_.on_disturbance(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kRecordedTopic, [this](const auto& m, const auto&) { logic_.on_recorded(m); },
                  {.wake = Wake::kListener});
  node_.on_status([this](const auto& m, const auto& info) { logic_.on_status(m, info); });
  node_.set_reaction([this] { logic_.react(); });
}

void PlantNode::start() {
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for vehicles 1, 2 and the supervisor's run info");
  std::string waiting_for;
  std::optional<dds::RunAnnouncement> run;
  dds::Watchdog watchdog(options_.startup_timeout);
  for (;;) {
    logic_.fail_if_peer_failed();
    run = node_.run_info();
    const std::string missing = logic_.waiting_to_start(run.has_value());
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
  dds::check_run_info(*run, scenario_, options_.clock, "plant");
  logic_.join(run->recorder);
  node_.wait_for_match(transport_.state_writer(), 2, "the agents' state readers", options_.startup_timeout);
  for (int id = 1; id <= kVehicles; ++id) {
    node_.wait_for_match(*transport_.command_readers()[static_cast<size_t>(id - 1)], 1,
                         fmt::format("agent {}'s command writer ({})", id, dds::command_topic(id).name),
                         options_.startup_timeout);
  }
  if (logic_.recording()) {
    node_.wait_for_match(transport_.trajectory_writer(), 1, "the recorder's trajectory reader",
                         options_.startup_timeout);
  }
  logic_.fail_if_peer_failed();
  fmt::print(stderr, "plant: vehicles 1 ({}) and 2 ({}) present; {} run of {} steps (run {})\n",
             logic_.roster().owner(1)->origin, logic_.roster().owner(2)->origin, dds::clock_name(options_.clock),
             logic_.last_step(), node_.run_id());
  node_.publish_status(dds::Phase::kReady, 0, "ready");
  if (!logic_.lockstep()) node_.publish_status(dds::Phase::kRunning, 0, "running");
}

void PlantNode::wait_for_grant(std::int64_t k, double timeout) {
  node_.wait_until(
      [&] {
        logic_.fail_if_peer_failed();
        return logic_.covered(k);
      },
      timeout, [&] { return logic_.stall_reason(k - 1, timeout); });
}

void PlantNode::wait_for_commands(std::int64_t k) {
  const double bound = k == 0 ? options_.startup_timeout : options_.step_timeout;
  node_.wait_until(
      [&] {
        logic_.fail_if_peer_failed();
        return logic_.answered(k);
      },
      bound, [&] { return logic_.stall_reason(k, bound); });
}

void PlantNode::follow_lockstep() {
  wait_for_grant(0, options_.startup_timeout);
  // Running once granted: a supervisor that hears a lockstep plant running
  // before its own first grant knows another supervisor holds the run.
  node_.publish_status(dds::Phase::kRunning, 0, "running");
  logic_.start_stepping();
  struct Turn {
    PlantNode& p;
    bool done() const { return p.logic_.stage() != PlantStage::kStepping; }
    void before_pump() { p.logic_.lockstep_turn(); }
    std::int64_t progress() const { return p.logic_.step(); }
    bool held() const { return p.logic_.paused(); }
    std::string stall(double bound) const { return p.logic_.stall_reason(p.logic_.step(), bound); }
    void after_pump() { p.transport_.write_trajectory(); }
  } turn{*this};
  dds::follow(node_, {options_.startup_timeout, options_.step_timeout, kResendPeriod}, turn);
  transport_.write_trajectory();
}

void PlantNode::run_realtime() {
  logic_.start_stepping();
  while (logic_.step() < logic_.last_step()) {
    wait_for_deadline(logic_.step());
    logic_.step_realtime();
    if (logic_.fault()) return;
    transport_.write_trajectory();
  }
  wait_for_deadline(logic_.last_step());
  logic_.finish_realtime();
  transport_.write_trajectory();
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
    logic_.fail_if_the_run_cannot_go_on(k);
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted");
    logic_.watch_realtime();
    if (const std::int64_t left = stop_pumping - dds::Pacer::now_ns(); left > 0) {
      node_.pump(static_cast<double>(left) * 1e-9);
    }
  } while (dds::Pacer::now_ns() < stop_pumping);
  const double lateness = static_cast<double>(pacer_.wait_until(deadline)) * 1e-9;
  // Commands that came during the pacer's sleep and spin: their listener
  // could not take them while this thread held the node's lock, and they
  // arrived by the deadline, so they count for this step.
  for (const dds::Reader* commands : transport_.command_readers()) node_.take_now(*commands);
  logic_.deadline_reached(k, lateness);
}

std::optional<std::string> PlantNode::hand_over_the_recording(bool run_done) {
  // The recorder confirms what it holds (barsim/recorded); while it is away
  // (frozen, cut off) the plant waits for it to come back, then sends the
  // kept states again; not when the run failed anyway. A recorder that
  // failed (it saw the run end badly, perhaps while this process was
  // stopped) confirms nothing more: not waited for either.
  const auto& buffer = transport_.recording();
  RecorderWatch& recorder = logic_.recorder();
  dds::Watchdog stalled(options_.step_timeout);
  dds::Watchdog away(run_done ? plant_options_.rejoin_timeout : 0.0);
  std::int64_t seen = buffer.acknowledged();
  std::string paused;  ///< as said: PAUSED while the recorder is away, so that the others wait, not time out
  try {
    recorder.report_lost_rows();
    for (;;) {
      recorder.watch(logic_.step());  // first: a recorder that came back is noted before it confirms the last row
      if (logic_.recording_confirmed() || node_.shutdown_requested()) break;
      if (run_done) logic_.say_whether_paused(paused);
      transport_.write_trajectory();
      if (buffer.acknowledged() != seen || recorder.away()) {
        seen = buffer.acknowledged();
        stalled.restart();
      }
      if (!recorder.away()) away.restart();
      if (stalled.expired() || recorder.failed() || (recorder.away() && away.expired())) break;
      node_.pump(dds::Node::kPollPeriod);
    }
  } catch (const std::exception& e) {
    return fmt::format("handing over the recording failed: {}", e.what());
  }
  return logic_.recording_problem();
}

std::optional<std::string> PlantNode::close_the_recording(dds::Phase phase) {
  if (!logic_.close_the_recording()) return std::nullopt;
  transport_.write_trajectory();
  if (!logic_.recording() || phase == dds::Phase::kInterrupted) return std::nullopt;
  const std::optional<std::string> incomplete = hand_over_the_recording(phase == dds::Phase::kDone);
  if (incomplete) fmt::print(stderr, "plant: {}\n", *incomplete);
  return phase == dds::Phase::kDone ? incomplete : std::nullopt;  // a recording that is not complete is never a success
}

void PlantNode::wait_for_the_agents() {
  node_.wait_until([&] { return logic_.agents_ended(); }, options_.step_timeout,
                   [&] { return logic_.agent_not_ended(options_.step_timeout); });
}

void PlantNode::deliver_events() {
  if (logic_.recorder().away()) return;  // a recorder away acknowledges nothing: the run has failed for it anyway
  transport_.deliver_events(options_.step_timeout);
}

void PlantNode::on_start() {
  start();
  started_ = std::chrono::steady_clock::now();
}

void PlantNode::on_follow() {
  if (logic_.lockstep()) {
    follow_lockstep();
  } else {
    run_realtime();
  }
  if (const auto& fault = logic_.fault()) throw dds::Stopped("plant: " + fault->message, fault->message);
}

std::string PlantNode::on_done() {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const std::string report = logic_.done_report(wall);
  fmt::print(stderr, "plant: {}\n", report);
  if (const auto incomplete = close_the_recording(dds::Phase::kDone)) throw std::runtime_error("plant: " + *incomplete);
  wait_for_the_agents();
  // The agents' acknowledgements matter only when the run completes (the
  // final state), and a dead agent would never give them.
  transport_.wait_for_acknowledgements(true, options_.step_timeout);
  deliver_events();
  return report;
}

void PlantNode::on_end(dds::Phase phase, const std::exception&) {
  close_the_recording(phase);
  transport_.wait_for_acknowledgements(false, options_.step_timeout);
  deliver_events();
}

void PlantNode::run() {
  dds::drive(node_, *this, {dds::Departure::kAfterTheSupervisor, dds::Departure::kAfterTheSupervisor},
             options_.startup_timeout);
}

}  // namespace barsim::plant
