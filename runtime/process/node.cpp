#include "runtime/process/node.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "runtime/process/main_support.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/run_identity.hpp"

namespace barsim::dds {

namespace {

/// Every loss waits this long before it stands, so that a freeze the watch
/// has not reported yet is not taken for the peer's death.
constexpr auto kLossGrace = std::chrono::milliseconds(100);
/// After a freeze, a lapsed peer that is alive is discovered again within
/// about half a second on the loopback config; it has the lease and this
/// much more to come back.
constexpr auto kRediscovery = std::chrono::seconds(1);

std::string count_word(size_t n) {
  static const char* words[] = {"no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine"};
  return n < 10 ? words[n] : std::to_string(n);
}

/// The plant and the agents carry the step; the others follow it.
bool carries_the_step(Role role) { return role == Role::kPlant || role == Role::kAgent; }

PeerClock::duration to_duration(double seconds) {
  return std::chrono::duration_cast<PeerClock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

Node::Node(const NodeOptions& options, ShutdownSignals& signals, Role role, int id, std::string name)
    : name_(std::move(name)),
      origin_(process_origin()),
      role_(role),
      id_(id),
      incarnation_(static_cast<std::uint32_t>(std::chrono::system_clock::now().time_since_epoch().count() ^
                                              static_cast<long>(getpid()))),
      lease_(options.liveliness_lease),
      domain_(options.domain),
      lock_(mutex_),
      config_(resolve_node_config(options)),
      scheduling_(options.rt_priority, options.clock == ClockMode::kLockstep && carries_the_step(role), name_),
      participant_(open_participant(
          ParticipantConfig{options.domain, read_middleware_config(config_.middleware_config_file, config_.middleware),
                            options.liveliness_lease, config_.middleware, node_security(config_, role, id)})),
      peers_([this](PeerClock::time_point lost_at) { return review_loss(lost_at); }),
      place_(role, id, incarnation_),
      digest_(role == Role::kLauncher ? "" : load_node_scenario(options).digest),
      signals_(&signals) {
  signals.attach(this, [this] {
    shutdown_.store(true);
    participant_->wake();
  });
  try {
    const auto& runs = subscribe(kRunTopic, [this](const auto& m, const auto& info) { on_run_info(m, info); },
                                 {.state_changes = true});
    run_id_ = config_.run_id;
    const bool fresh = run_id_.empty() && role == Role::kSupervisor;  // nobody can hold a new random id
    if (run_id_.empty()) run_id_ = fresh ? new_run_id() : join_the_run_on_the_domain(options, runs);
    run_ = lobby_.holder(run_id_);
    participant_->join_run(run_partition(run_id_));
    const auto& statuses = subscribe(
        kStatusTopic, [this](const StatusMessage& status, const SampleInfo& info) { on_status_sample(status, info); },
        {.state_changes = true});
    // Before this process says anything in the run (its own status writer
    // is made after this): a newcomer refused leaves no trace in it.
    if (role != Role::kLauncher && !fresh) claim_the_place(options, runs, statuses);
    status_.emplace(*participant_, kStatusTopic, options.liveliness_lease);
  } catch (...) {
    signals.detach(this);  // the destructor does not run
    throw;
  }
}

void Node::on_run_info(const RunAnnouncement& run, const SampleInfo& info) {
  lobby_.update(run, info);
  if (run_id_.empty() || run.run_id != run_id_) return;
  if (auto holder = lobby_.holder(run_id_)) run_ = std::move(holder);  // else the last known: its supervisor left
}

void Node::on_status_sample(const StatusMessage& status, const SampleInfo& info) {
  const auto instance = std::make_tuple(status.role, status.id, status.incarnation);
  if (info.alive) {
    statuses_heard_.insert(instance);
  } else {
    statuses_heard_.erase(instance);
  }
  peers_.update(status, info);
  place_.update(status, info);
  if (status_hook_) status_hook_(status, info);
}

void Node::wait_for_discovery(const std::function<std::pair<std::int32_t, std::int32_t>()>& counts,
                              const std::function<bool()>& ready, double timeout,
                              const std::function<std::string()>& what) {
  DiscoveryWait discovery;
  wait_until(
      [&] {
        const auto [matched, heard] = counts();
        return discovery.settled(matched, heard) && ready();
      },
      timeout, what);
}

void Node::claim_the_place(const NodeOptions& options, const Reader& runs, const Reader& statuses) {
  // Every process has one status writer, every supervisor one announcement
  // writer: once as many of each are heard as are matched, for a while.
  wait_for_discovery(
      [&] {
        return std::make_pair(statuses.matched() + runs.matched(),
                              static_cast<std::int32_t>(statuses_heard_.size() + lobby_.announcements()));
      },
      [] { return true; }, options.startup_timeout,
      [&] {
        return fmt::format("the processes of run {} were not all heard within {} s", run_id_, options.startup_timeout);
      });
  const auto taken = [&](const Claim& c) { return PlaceTaken(taken_message(name_, run_id_, domain_, c)); };
  // An agent that flies the vehicle may have died an instant ago: its lease
  // lapses and the loss stands within this (a service manager's restart).
  const double bound = 2.0 * lease_ + 1.0;
  std::optional<Watchdog> waited;
  wait_until(
      [&] {
        const Claim c = claim(Newcomer{role_, id_, incarnation_, digest_}, lobby_.holder(run_id_), peers_);
        if (c.outcome == Claim::Outcome::kFree) return true;
        if (c.outcome == Claim::Outcome::kTaken) throw taken(c);
        if (c.outcome == Claim::Outcome::kMismatch) throw PlaceTaken(fmt::format("{}: {}: {}", name_, c.why, c.advice));
        if (c.outcome == Claim::Outcome::kEnded) {
          throw PlaceTaken(fmt::format("{}: run {} on domain {} has ended: {}; this process takes no part ({})", name_,
                                       run_id_, domain_, c.why, c.advice));
        }
        if (!waited) waited.emplace(bound);
        if (waited->expired()) {
          throw taken(Claim{c.outcome, fmt::format("{} (still live after {} s)", c.why, bound), c.advice});
        }
        return false;
      },
      options.startup_timeout, [&] { return fmt::format("could not take its place in run {}", run_id_); });
}

std::string Node::join_the_run_on_the_domain(const NodeOptions& options, const Reader& runs) {
  // Every supervisor has one announcement writer: once as many runs are known
  // as writers are matched, every supervisor discovered so far has been heard
  // (DiscoveryWait). Only a process started without --run-id waits; barsim
  // run gives its children theirs.
  wait_for_discovery([&] { return std::make_pair(runs.matched(), static_cast<std::int32_t>(lobby_.announcements())); },
                     [&] { return lobby_.announcements() > 0; }, options.startup_timeout,
                     [&] {
                       return fmt::format(
                           "no run announced on domain {} within {} s: start barsim-supervisor, or pass "
                           "--run-id",
                           domain_, options.startup_timeout);
                     });
  const std::vector<RunAnnouncement> runs_heard = lobby_.holders();
  if (runs_heard.size() == 1) return runs_heard.front().run_id;
  std::vector<std::string> seen;
  for (const RunAnnouncement& run : runs_heard)
    seen.push_back(fmt::format("{} (supervisor {})", run.run_id, run.supervisor));
  const std::string last = seen.back();
  seen.pop_back();
  throw UsageError(fmt::format("{}: {} runs on domain {}: {} and {}; pass --run-id", name_,
                               count_word(runs_heard.size()), domain_, fmt::join(seen, ", "), last));
}

LossReview Node::review_loss(PeerClock::time_point lost_at) const {
  const std::optional<FreezeWatch::Freeze> freeze = freeze_.last();
  if (!freeze || !FreezeWatch::explains(*freeze, lost_at, to_duration(lease_))) return {lost_at + kLossGrace, ""};
  const auto wait = to_duration(lease_) + kRediscovery;
  return {
      freeze->ended + wait,
      fmt::format(" after this process had not run for {:.1f} s, and it did not come back within {:.1f} s",
                  std::chrono::duration<double>(freeze->length).count(), std::chrono::duration<double>(wait).count()),
      true};
}

Node::~Node() {
  signals_->detach(this);
  stop_listening();
  lock_.unlock();
  status_.reset();
  readers_.clear();
}

void Node::stop_listening() {
  unlocked([&] {
    participant_->stop_listeners();
    return true;
  });
}

bool Node::on_data_available(Reader& reader) {
  scheduling_.apply_to_this_thread();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock) return false;
  if (listener_failure_) return true;
  try {
    reader.take();
    if (reaction_) reaction_();
  } catch (...) {
    listener_failure_ = std::current_exception();
    notify();
  }
  return true;
}

void Node::notify() { participant_->wake(); }

void Node::take_now(const Reader& reader) {
  const auto owned = std::find_if(readers_.begin(), readers_.end(), [&](const auto& r) { return r.get() == &reader; });
  if (owned == readers_.end()) throw std::logic_error(name_ + ": take_now: not a reader of this node");
  (*owned)->take();
}

bool Node::just_resumed() {
  // Peers drop a process after a lease without a word from it.
  const std::optional<FreezeWatch::Freeze> freeze = freeze_.last();
  if (!freeze || freeze->length < to_duration(lease_) / 2) return false;
  const FreezeWatch::Clock::time_point began = freeze->ended - freeze->length;  // the same while the watch sleeps
  if (began == resumed_from_) return false;
  resumed_from_ = began;
  return true;
}

void Node::pump(double timeout) {
  const bool resumed = just_resumed();
  const std::vector<Reader*> ready = unlocked([&] {
    if (resumed) participant_->resumed();
    return participant_->wait(timeout);
  });
  if (listener_failure_) std::rethrow_exception(listener_failure_);
  bool listened = false;  // a listener's reader handed over: the reaction runs after it, as in the listener
  for (Reader* reader : ready) {
    reader->take();
    listened = listened || std::find(listened_.begin(), listened_.end(), reader) != listened_.end();
  }
  for (Reader* reader : batched_) reader->take();
  // Before anything this process would do on what it just took.
  if (const std::optional<Claim> lost = place_.lost_to())
    throw PlaceTaken(taken_message(name_, run_id_, domain_, *lost));
  if (listened && reaction_) reaction_();
  for (const auto& hook : after_pump_) hook();
}

void Node::publish_status(Phase phase, std::int64_t step, const std::string& message) {
  place_.published(phase);
  status_->write(StatusMessage{role_, id_, incarnation_, phase, step, origin_, message});
}

bool Node::deliver_status() {
  return unlocked([&] { return status_->writer().wait_for_acks(2.0 * lease_); });
}

void check_run_info(const RunAnnouncement& run, const Scenario& scenario, ClockMode clock, const std::string& who) {
  const auto mismatch = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
    throw UsageError(
        fmt::format("{}: the supervisor of run {} ({}) runs {} = {}, but this process has {} = "
                    "{}: start every process with the same scenario and options",
                    who, run.run_id, run.supervisor, what, theirs, what, ours));
  };
  if (scenario.name != run.scenario) mismatch("scenario", run.scenario, scenario.name);
  if (scenario.digest != run.scenario_digest) mismatch("scenario digest", run.scenario_digest, scenario.digest);
  if (run.clock != clock) mismatch("clock", clock_name(run.clock), clock_name(clock));
  if (run.control_period != scenario.simulation.control_period) {
    mismatch("control_period", fmt::format("{}", run.control_period),
             fmt::format("{}", scenario.simulation.control_period));
  }
  if (run.last_step != scenario.simulation.steps()) {
    mismatch("last step", fmt::format("{}", run.last_step), fmt::format("{}", scenario.simulation.steps()));
  }
  if (run.seed != scenario.simulation.seed) {
    mismatch("seed", fmt::format("{}", run.seed), fmt::format("{}", scenario.simulation.seed));
  }
}

}  // namespace barsim::dds
