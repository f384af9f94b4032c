#include "plant/plant_node.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "runtime/run_close.hpp"

namespace barsim::plant {
namespace {

constexpr std::int64_t kProgressEvery = 50;      // steps between progress reports
constexpr double kResendPeriod = 0.5;            // [s] a rejoining agent gets the current state again this often
constexpr std::uint32_t kRejectionsPrinted = 10;  // then every 100th

bool finite(const barsim_msg_Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

double norm(const barsim_msg_Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

double seconds_between(dds_time_t from, dds_time_t to) { return static_cast<double>(to - from) * 1e-9; }

}  // namespace

PlantNode::PlantNode(const dds::NodeOptions& options, const PlantOptions& plant_options, dds::ShutdownSignals& signals)
    : options_(options),
      plant_options_(plant_options),
      scenario_(dds::load_node_scenario(options)),
      h_(scenario_.simulation.control_period),
      last_step_(scenario_.simulation.steps()),
      lockstep_(options.clock == dds::ClockMode::kLockstep),
      node_(options, signals, barsim_msg_ROLE_PLANT, 0, "plant"),
      states_(node_.participant(), dds::kStateTopic),
      trajectory_(node_.participant()),
      progress_(node_.participant(), dds::kProgressTopic),
      assignments_(node_.participant(), dds::kAssignmentTopic),
      incidents_(node_.participant(), dds::kIncidentTopic),
      plant_(scenario_.model, scenario_.simulation.plant(), initial_state(scenario_).x),
      disturbance_numbers_("disturbance", static_cast<std::uint32_t>(scenario_.disturbances.size())) {
  using Wake = dds::Node::Wake;
  commands_ = &node_.subscribe(dds::kCommandTopic, [this](const auto& m, const auto& info) { on_command(m, info); },
                               {.wake = Wake::kListener});
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { grant_ = m; }, {.wake = Wake::kListener});
  node_.subscribe(dds::kDisturbanceTopic, [this](const auto& m, const auto&) { on_disturbance(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kStatusTopic, [this](const auto& m, const auto& info) { on_status(m, info); },
                  {.state_changes = true});
  node_.subscribe(dds::kRunTopic, [this](const auto& m, const auto&) { run_ = dds::from_msg(m); });
  node_.set_reaction([this] {
    if (lockstep_ && stepping_) {
      advance();
    } else {
      node_.notify();  // the node's thread waits for this data (the first grant, realtime commands)
    }
  });
}

void PlantNode::reject(const std::string& reason) {
  ++rejected_commands_;
  const std::uint32_t n = ++rejection_reasons_[reason.substr(0, reason.find(':'))];
  if (n <= kRejectionsPrinted || n % 100 == 0) {
    fmt::print(stderr, "plant: rejected a command ({} so far): {}\n", rejected_commands_, reason);
  }
}

void PlantNode::on_command(const barsim_msg_VehicleCommand& m, const dds_sample_info_t& info) {
  // The policy (docs/reliability.md): a rejected command is dropped and
  // counted; the plant keeps waiting for a valid one (lockstep, up to the
  // step timeout) or holds the previous one (realtime).
  if (m.vehicle_id != 1 && m.vehicle_id != 2) {
    return reject(fmt::format("unknown vehicle id: {} (expected 1 or 2)", m.vehicle_id));
  }
  const size_t j = static_cast<size_t>(m.vehicle_id - 1);
  Vehicle& v = vehicles_[j];
  if (!v.owner || m.incarnation != v.owner->incarnation) {
    return reject(fmt::format("not from the assigned agent: vehicle {}'s command from incarnation {} ({})", j + 1,
                              m.incarnation, v.owner ? "vehicle assigned to another agent" : "vehicle unassigned"));
  }
  if (!finite(m.u) || !finite(m.thrust) || !finite(m.r) || !std::isfinite(m.xi) || !finite(m.r_next) ||
      !std::isfinite(m.xi_next)) {
    return reject(fmt::format("non-finite values: vehicle {}'s command for step {}", j + 1, m.step));
  }
  const double limit = plant_options_.max_thrust_factor *
                       (scenario_.model.m_vehicle(static_cast<int>(j)) + scenario_.model.m()) * scenario_.model.g();
  if (norm(m.thrust) > limit) {
    return reject(fmt::format("implausibly large thrust: vehicle {}'s |thrust| = {:.4g} N for step {} (limit {:.4g} N "
                              "= {} (m_j + m) g)",
                              j + 1, norm(m.thrust), m.step, limit, plant_options_.max_thrust_factor));
  }
  const bool wrong_step = lockstep_ ? m.step != k_ : (m.step > k_ || (v.valid && m.step <= v.command.step));
  if (wrong_step) {
    return reject(fmt::format("wrong step: vehicle {}'s command for step {} while the plant is at step {}", j + 1,
                              m.step, k_));
  }
  v.command = dds::from_msg(m);
  v.received = info.source_timestamp;
  v.valid = true;
  v.rejoining = false;  // the new agent answered
}

void PlantNode::on_disturbance(const barsim_msg_Disturbance& m) {
  const DisturbanceEvent e = dds::from_msg(m);
  std::optional<std::string> problem;
  if (!e.force.allFinite() || !std::isfinite(e.time) || !std::isfinite(e.duration) || !std::isfinite(e.bar_offset) ||
      e.duration <= 0.0) {
    problem = "non-finite values or a duration that is not positive";
  } else {
    problem = disturbance_numbers_.admit(e.sequence);
  }
  if (!problem) return disturbances_.add(e);
  ++rejected_disturbances_;
  fmt::print(stderr, "plant: rejected disturbance {} (t = {} s): {}\n", e.sequence, e.time, *problem);
}

void PlantNode::incident(int kind, size_t j, double latency, const std::string& message) {
  barsim_msg_Incident m{k_, plant_.time(), kind, j < 2 ? static_cast<int32_t>(j + 1) : 0, latency,
                        const_cast<char*>(message.c_str())};
  incidents_.write(m);
  fmt::print(stderr, "plant: {}\n", message);
}

void PlantNode::assign(size_t j, const Owner& owner) {
  Vehicle& v = vehicles_[j];
  v.owner = owner;
  assignments_.write(barsim_msg_Assignment{static_cast<int32_t>(j + 1), owner.incarnation,
                                           const_cast<char*>(owner.origin.c_str())});
  if (v.lost) {
    v.lost = false;
    v.rejoining = true;
    incident(barsim_msg_INCIDENT_REJOINED, j, 0.0,
             fmt::format("vehicle {} rejoined at step {}: agent {} took it over", j + 1, k_, owner.origin));
  }
}

void PlantNode::vehicle_lost(size_t j) {
  Vehicle& v = vehicles_[j];
  const std::string origin = v.owner->origin;
  v.owner.reset();
  v.lost = true;
  v.rejoining = false;
  v.lost_at_step = k_;
  assignments_.write(barsim_msg_Assignment{static_cast<int32_t>(j + 1), 0, const_cast<char*>("")});
  const double latency = v.valid ? seconds_between(v.received, dds_time()) : 0.0;
  const std::string what =
      lockstep_ ? fmt::format("paused at step {}, waiting up to {} s for an agent to rejoin", k_,
                              plant_options_.rejoin_timeout)
                : (plant_options_.on_vehicle_loss == PlantOptions::LossPolicy::kHold
                       ? "holding its last command"
                       : "aborting the run (--on-vehicle-loss abort)");
  incident(barsim_msg_INCIDENT_LOST, j, latency,
           fmt::format("vehicle {} lost at step {}: agent {}'s liveliness lapsed, detected {:.3f} s after its last "
                       "command; {}",
                       j + 1, k_, origin, latency, what));
  if (!lockstep_ && plant_options_.on_vehicle_loss == PlantOptions::LossPolicy::kAbort) {
    throw std::runtime_error(fmt::format("plant: vehicle {}'s agent {} was lost at step {} (detected {:.3f} s after "
                                         "its last command)",
                                         j + 1, origin, k_, latency));
  }
}

void PlantNode::on_status(const barsim_msg_Status& m, const dds_sample_info_t& info) {
  peers_.update(m, info);
  if (m.role != barsim_msg_ROLE_AGENT || (m.id != 1 && m.id != 2)) return;
  const size_t j = static_cast<size_t>(m.id - 1);
  Vehicle& v = vehicles_[j];
  // A process's status instance went not-alive (its own sample, or on a status
  // still unread): lost if it is the owner, unfinished.
  if (info.instance_state != DDS_IST_ALIVE) {
    const dds::PeerStatus* peer = peers_.find(barsim_msg_ROLE_AGENT, m.id);
    if (v.owner && v.owner->incarnation == m.incarnation && peer != nullptr && peer->phase == dds::kPhaseLost) {
      vehicle_lost(j);
    }
    return;
  }
  if (m.phase != barsim_msg_PHASE_READY && m.phase != barsim_msg_PHASE_RUNNING) return;
  if (!v.owner) {
    assign(j, Owner{m.incarnation, m.origin});
  } else if (v.owner->incarnation != m.incarnation && v.refused != m.incarnation) {
    v.refused = m.incarnation;
    incident(barsim_msg_INCIDENT_REFUSED, j, 0.0,
             fmt::format("refused agent {} for vehicle {}: it is flown by agent {}", m.origin, j + 1,
                         v.owner->origin));
  }
}

std::string PlantNode::lost_vehicles() const {
  std::vector<std::string> lost;
  for (size_t j = 0; j < 2; ++j) {
    if (vehicles_[j].lost || vehicles_[j].rejoining) {
      lost.push_back(fmt::format("vehicle {} ({})", j + 1, vehicles_[j].lost ? "no agent" : "agent rejoining"));
    }
  }
  return fmt::format("{}", fmt::join(lost, ", "));
}

std::string PlantNode::missing_vehicles() const {
  std::vector<std::string> missing;
  for (size_t j = 0; j < 2; ++j) {
    if (!vehicles_[j].owner) missing.push_back(fmt::format("vehicle {}", j + 1));
  }
  return fmt::format("{}", fmt::join(missing, ", "));
}

void PlantNode::fail_if_peer_failed() const {
  peers_.throw_if_ended("plant");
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
  fmt::print(stderr, "plant: vehicles 1 ({}) and 2 ({}) present; {} run of {} steps\n", vehicles_[0].owner->origin,
             vehicles_[1].owner->origin, dds::clock_name(options_.clock), last_step_);
  node_.publish_status(barsim_msg_PHASE_READY, 0, "ready");
  node_.publish_status(barsim_msg_PHASE_RUNNING, 0, "running");
}

bool PlantNode::answered(std::int64_t k) const {
  for (const Vehicle& v : vehicles_) {
    if (!v.valid || v.command.step != k || !v.owner) return false;
  }
  return true;
}

bool PlantNode::covered(std::int64_t k) const {
  return grant_ && grant_->horizon_step >= k && disturbance_numbers_.holds_first(grant_->disturbances_issued);
}

bool PlantNode::streams_matched() const {
  return states_.writer().matched() >= 2 && commands_->reader().matched() >= 2;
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
      const Vehicle& v = vehicles_[j];
      if (v.valid && v.command.step == k && v.owner) continue;
      late.push_back(v.valid ? fmt::format("vehicle {} (last answered step {})", j + 1, v.command.step)
                             : fmt::format("vehicle {} (no command yet)", j + 1));
    }
    return fmt::format("no command for step {} from {} within {} s", k, fmt::join(late, ", "), bound);
  }
  if (!grant_) return fmt::format("no time grant from the supervisor within {} s", bound);
  if (grant_->horizon_step < k + 1) {
    return fmt::format("no time grant covering step {} within {} s (granted up to step {})", k + 1, bound,
                       grant_->horizon_step);
  }
  return fmt::format("disturbance {} not received within {} s (granted with {} issued)",
                     *disturbance_numbers_.first_missing(grant_->disturbances_issued), bound,
                     grant_->disturbances_issued);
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
  while (k_ < last_step_ && answered(k_) && covered(k_ + 1)) {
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
  bool any_lost = false;
  for (size_t j = 0; j < 2; ++j) {
    const Vehicle& v = vehicles_[j];
    if (v.lost) {
      any_lost = true;
      if (rejoin.expired()) {
        throw dds::WatchdogExpired(fmt::format("plant: vehicle {} was lost at step {} and no agent rejoined within "
                                               "{} s (--rejoin-timeout)",
                                               j + 1, v.lost_at_step, rejoin.bound()));
      }
    }
  }
  if (!any_lost) rejoin.restart();
  // A rejoining agent needs the current state again (it missed it); the
  // other agent ignores a state it has answered.
  const bool resend = std::any_of(vehicles_.begin(), vehicles_.end(), [](const Vehicle& v) { return v.rejoining; });
  if (resend && streams_matched()) states_.write(last_state_);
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
  dds::Watchdog rejoin(plant_options_.rejoin_timeout);
  std::int64_t seen = k_;
  bool paused = false;
  while (!finished_ && !fault_) {
    fail_if_peer_failed();
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted");
    if (const auto gone = peers_.lost({barsim_msg_ROLE_SUPERVISOR}); gone && answered(k_) && !covered(k_ + 1)) {
      throw std::runtime_error(fmt::format("plant: {}: stopped at step {}, the last step it granted", *gone, k_));
    }
    watch_lost_vehicles(rejoin);
    const bool waiting_for_rejoin =
        std::any_of(vehicles_.begin(), vehicles_.end(), [](const Vehicle& v) { return v.lost || v.rejoining; });
    if (waiting_for_rejoin != paused) {
      paused = waiting_for_rejoin;
      node_.publish_status(paused ? barsim_msg_PHASE_PAUSED : barsim_msg_PHASE_RUNNING, k_,
                           paused ? fmt::format("paused at step {}: waiting for {}", k_, lost_vehicles())
                                  : fmt::format("resumed at step {}", k_));
    }
    if (k_ != seen || waiting_for_rejoin) {
      seen = k_;
      watchdog = dds::Watchdog(options_.step_timeout);
    }
    if (watchdog.expired()) throw dds::WatchdogExpired("plant: " + stall_reason(k_, watchdog.bound()));
    node_.pump(std::min(kResendPeriod, watchdog.remaining()));
    write_trajectory();
  }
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
  write_trajectory();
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
    if (const auto gone = peers_.lost({barsim_msg_ROLE_SUPERVISOR})) {  // no more events: the run cannot go on
      throw std::runtime_error(fmt::format("plant: {}: stopped at step {}", *gone, k));
    }
    if (node_.shutdown_requested()) throw dds::Interrupted("plant: interrupted");
    node_.pump(static_cast<double>(deadline - dds_time()) * 1e-9);
  }
  for (size_t j = 0; j < 2; ++j) {
    const Vehicle& v = vehicles_[j];
    if (v.command.step < k) ++deadline_misses_;
    const std::int64_t age = k - v.command.step;
    if (!v.lost && !v.rejoining && static_cast<double>(age) * h_ > options_.step_timeout) {
      throw std::runtime_error(fmt::format("plant: vehicle {}'s newest command is for step {}, {} steps ({:.3f} s) "
                                           "old at step {}: more than the step timeout of {} s",
                                           j + 1, v.command.step, age, static_cast<double>(age) * h_, k,
                                           options_.step_timeout));
    }
  }
}

dds::PlantSample PlantNode::sample(std::int64_t k, const std::array<dds::HeldCommand, 2>& held,
                                   std::uint32_t flags) const {
  dds::PlantSample s;
  s.step = k;
  s.t = plant_.time();
  s.x = plant_.state();
  s.tension = plant_.tensions();
  s.residual = plant_.residual();
  s.held = held;
  s.rejected_commands = rejected_commands_;
  s.flags = flags;
  return s;
}

void PlantNode::publish_state(std::int64_t k) {
  publish(sample(k, applied_, k == last_step_ ? barsim_msg_STATE_FINAL : 0u));
  if (k % kProgressEvery == 0 || k == last_step_) publish_progress(k);
}

void PlantNode::publish_progress(std::int64_t k) {
  if (k == progress_reported_) return;
  progress_reported_ = k;
  progress_.write(barsim_msg_Progress{k, static_cast<double>(k) * h_});
}

void PlantNode::publish(const dds::PlantSample& sample) {
  state_published_ = true;
  last_state_ = dds::to_msg(sample);
  states_.write(last_state_);
  if (trajectory_.add(last_state_)) node_.notify();
}

void PlantNode::write_trajectory() {
  if (!trajectory_.has_closed()) return;
  auto batches = trajectory_.take_closed();
  node_.unlocked([&] {
    for (const auto& batch : batches) trajectory_.write(batch);
    return true;
  });
}

std::array<dds::HeldCommand, 2> PlantNode::hold() const {
  const dds_time_t now = dds_time();
  std::array<dds::HeldCommand, 2> out;
  for (size_t j = 0; j < 2; ++j) {
    const Vehicle& v = vehicles_[j];
    out[j] = dds::HeldCommand{v.command.step, seconds_between(v.received, now), v.command.command};
  }
  return out;
}

void PlantNode::integrate(std::int64_t k) {
  applied_ = hold();
  const Loads disturbance = disturbances_.over_step(k, h_, plant_.state().n());
  const StepDiagnostics& step =
      plant_.step(with_thrust(disturbance, {applied_[0].command.thrust, applied_[1].command.thrust}));
  fault_ = check_physics(plant_.state(), step, plant_.time());
  if (!fault_) return;
  // The state after the step is not valid physics: publish it flagged so that
  // the recorder can close the row of step k, and stop.
  publish(sample(k + 1, applied_, barsim_msg_STATE_FAULT));
  incident(barsim_msg_INCIDENT_FAULT, 2, 0.0, fault_->message);
}

void PlantNode::publish_epilogue() {
  epilogue_published_ = true;
  publish(sample(k_, hold(), barsim_msg_STATE_EPILOGUE));
  trajectory_.close();
}

void PlantNode::finish(int phase, const std::string& message) {
  // A run that ends early still closes the row of its last state when that
  // state's commands are in (a physical fault closed it already).
  if (state_published_ && !epilogue_published_ && !fault_ && (!lockstep_ || answered(k_))) publish_epilogue();
  trajectory_.close();
  write_trajectory();
  // Acknowledged by the recorder before it learns that the run ended; the
  // agents' acknowledgements matter only when the run completes (the final
  // state), and a dead agent would never give them.
  node_.unlocked([&] {
    return (phase != barsim_msg_PHASE_DONE || states_.writer().wait_for_acks(options_.step_timeout)) &&
           trajectory_.writer().wait_for_acks(options_.step_timeout);
  });
  node_.publish_status(phase, k_, message);
  if (phase != barsim_msg_PHASE_INTERRUPTED) dds::leave_after_the_supervisor(node_, peers_, options_.startup_timeout);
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
    if (fault_) throw PhysicsStopped("plant: " + fault_->message);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::string report =
        fmt::format("done at step {} (t = {} s) in {:.3f} s wall: {:.0f} steps/s; {} commands and {} disturbances "
                    "rejected; {} deadline misses",
                    last_step_, plant_.time(), wall, static_cast<double>(last_step_) / wall, rejected_commands_,
                    rejected_disturbances_, deadline_misses_);
    fmt::print(stderr, "plant: {}\n", report);
    finish(barsim_msg_PHASE_DONE, report);
  } catch (const PhysicsStopped& e) {
    finish(barsim_msg_PHASE_STOPPED, fault_->message);
    throw;
  } catch (const dds::Interrupted& e) {
    finish(barsim_msg_PHASE_INTERRUPTED, fmt::format("{} (at step {})", e.what(), k_));
    throw;
  } catch (const std::exception& e) {
    finish(barsim_msg_PHASE_FAILED, e.what());
    throw;
  }
}

}  // namespace barsim::plant
