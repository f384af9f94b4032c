// What every barsim process shares: its options, its participant (on the
// configured middleware config, never a vendor's defaults), the run it
// belongs to (its partition), an event loop over the participant's wait, its
// status, what it knows of the others, and bounded waits. Speaks only the
// middleware interface (runtime/transport/middleware.hpp).
#pragma once

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "runtime/process/freeze_watch.hpp"
#include "runtime/process/node_options.hpp"
#include "runtime/process/realtime.hpp"
#include "runtime/process/signals.hpp"
#include "runtime/protocol/peers.hpp"
#include "runtime/protocol/run_lobby.hpp"
#include "runtime/protocol/topics.hpp"
#include "runtime/protocol/watchdog.hpp"
#include "runtime/transport/middleware.hpp"

namespace barsim::dds {

/// A process's middleware presence and its event loop. Handlers never run
/// concurrently: the node's own thread holds the node's lock except while it
/// waits on its participant, and a listener runs its handler only when it
/// gets the same lock at once (else the node's thread takes the reader at
/// its next pump): no middleware thread ever waits for the node's lock.
class Node {
 public:
  /// id is the vehicle id for agents (0 otherwise). The
  /// supervisor makes its run (the options' run id, else a new one); every
  /// other process takes part in the run the options name, else in the one
  /// run announced on the domain: it waits for one (up to the startup
  /// timeout) and throws UsageError if it sees several.
  Node(const NodeOptions& options, ShutdownSignals& signals, Role role, int id, std::string name);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// Where the node's members make their writers (Publication).
  Participant& participant() { return *participant_; }
  const std::string& name() const { return name_; }
  const std::string& origin() const { return origin_; }
  const std::string& run_id() const { return run_id_; }
  /// The process's options as resolved when it started (node_options.hpp).
  const NodeConfig& config() const { return config_; }
  Role role() const { return role_; }
  int id() const { return id_; }
  double liveliness_lease() const { return lease_; }
  /// The supervisor's announcement of this process's run, once it arrived
  /// (kept after the supervisor left).
  const std::optional<RunAnnouncement>& run_info() const { return run_; }
  /// The live announcement that holds this process's run id (run_lobby.hpp).
  std::optional<RunAnnouncement> holder_of_the_run() const { return lobby_.holder(run_id_); }
  /// The digest of this process's scenario file (core/scenario/scenario_digest.hpp).
  const std::string& scenario_digest() const { return digest_; }
  int domain() const { return domain_; }
  /// What this process knows of the others (from barsim/status).
  const PeerTable& peers() const { return peers_; }
  /// Called for every status sample (and instance change), after the peer table took it.
  void on_status(std::function<void(const StatusMessage&, const SampleInfo&)> hook) { status_hook_ = std::move(hook); }
  /// The latest time this process was frozen, if it was.
  std::optional<FreezeWatch::Freeze> last_freeze() const { return freeze_.last(); }

  /// How a subscription's samples reach its handler: kOnData wakes the
  /// node's thread, kBatch is handled at every pump (a passive consumer),
  /// kListener at once on the middleware's delivery thread, followed by the
  /// reaction (the per-step hot path).
  using Wake = dds::Wake;

  struct SubscribeOptions {
    Wake wake = Wake::kOnData;
    bool newest_only = false;    ///< a stream reader keeps only the latest sample
    bool state_changes = false;  ///< the handler also sees instance state changes (info.valid_data false)
  };

  /// Subscribes to a topic (the reader is the node's) and calls
  /// handler(const T&, const SampleInfo&) for every sample.
  template <typename T, typename Handler>
  const Reader& subscribe(const TopicSpec<T>& spec, Handler handler, SubscribeOptions options = {}) {
    ReaderOptions reader_options{options.wake, options.newest_only, options.state_changes, {}};
    if (options.wake == Wake::kListener) reader_options.on_data = [this](Reader& r) { return on_data_available(r); };
    readers_.push_back(
        participant_->create_reader(spec, std::move(reader_options), SampleHandler<T>(std::move(handler))));
    Reader& reader = *readers_.back();
    if (options.wake == Wake::kBatch) batched_.push_back(&reader);
    if (options.wake == Wake::kListener) listened_.push_back(&reader);
    if (options.wake == Wake::kListener) reader.take();  // samples that arrived before the listener was set
    return reader;
  }

  /// Waits until an endpoint has matched at least `count` peers. A stream
  /// needs both ends matched before its first sample: a volatile reader that
  /// has not yet matched a writer drops what that writer sent before.
  template <typename Endpoint>
  void wait_for_match(const Endpoint& endpoint, std::int32_t count, const std::string& what, double timeout) {
    wait_until(
        [&] { return endpoint.matched() >= count; }, timeout,
        [&] { return fmt::format("{}: {} of {} matched within {} s", what, endpoint.matched(), count, timeout); });
  }

  /// Detaches every listener, with the lock released so that callbacks in
  /// flight (a middleware may deliver instance changes from other threads
  /// too) can finish. Idempotent. Classes that own endpoints next to the
  /// node call this first in their destructor, before those endpoints go.
  void stop_listening();

  /// Runs after every listener handler, with the lock held: where a node
  /// advances as far as the data allows.
  void set_reaction(std::function<void()> react) { reaction_ = std::move(react); }
  /// Wakes the node's thread from its waitset (from a reaction).
  void notify();
  /// Runs after every pump, on the node's thread with the lock held: where
  /// what listeners queued is written (a write that may wait for
  /// acknowledgements never runs on the middleware's delivery thread).
  void after_pump(std::function<void()> hook) { after_pump_.push_back(std::move(hook)); }

  /// Takes a listener's reader now, on the node's thread: the samples that
  /// arrived while this thread held the lock, which the listener handed over
  /// to the next pump (a realtime step takes its commands at its deadline).
  /// Runs their handler, not the reaction.
  void take_now(const Reader& reader);

  /// Waits once (at most timeout seconds) with the lock released, then runs
  /// the handlers of whatever triggered and those of every batched
  /// subscription. Rethrows what a listener handler threw.
  void pump(double timeout);

  /// Pumps until done() holds, checking it at least every kPollPeriod (it
  /// may depend on matches or on listener data, which do not wake the
  /// waitset). Throws Interrupted on a shutdown signal and WatchdogExpired
  /// with "<name>: <what()>" after timeout seconds.
  template <typename Done, typename Describe>
  void wait_until(Done done, double timeout, Describe what) {
    Watchdog watchdog(timeout);
    while (!done()) {
      if (shutdown_requested()) throw Interrupted(name_ + ": interrupted by a signal");
      if (watchdog.expired()) throw WatchdogExpired(name_ + ": " + what());
      pump(std::min(kPollPeriod, watchdog.remaining()));
    }
  }
  static constexpr double kPollPeriod = 0.05;  ///< [s]

  /// Runs f with the lock released: for calls that need the middleware's
  /// delivery thread (waiting for acknowledgements), which may be waiting for the lock.
  template <typename F>
  auto unlocked(F&& f) {
    lock_.unlock();
    struct Relock {
      std::unique_lock<std::mutex>& lock;
      ~Relock() { lock.lock(); }
    } relock{lock_};
    return f();
  }

  bool shutdown_requested() const { return shutdown_.load(); }
  void publish_status(Phase phase, std::int64_t step, const std::string& message);
  /// From the node's thread, after its final status: waits (up to two
  /// leases) until every peer still matched has it, so that none sees this
  /// participant leave before its last word. False if one did not confirm.
  bool deliver_status();
  std::uint32_t incarnation() const { return incarnation_; }

 private:
  /// A listener's data, on the middleware's delivery thread: handled at
  /// once if the node's lock is free; false if not (the node's thread has
  /// it, and takes the reader at its next pump).
  bool on_data_available(Reader& reader);
  void on_run_info(const RunAnnouncement& run, const SampleInfo& info);
  void on_status_sample(const StatusMessage& status, const SampleInfo& info);
  /// Waits until what discovery found may be believed (DiscoveryWait over
  /// the writers matched and heard from that counts() gives) and ready().
  void wait_for_discovery(const std::function<std::pair<std::int32_t, std::int32_t>()>& counts,
                          const std::function<bool()>& ready, double timeout, const std::function<std::string()>& what);
  /// The run id of the one run announced on the domain (waits for it).
  std::string join_the_run_on_the_domain(const NodeOptions& options, const Reader& runs);
  /// Takes this process's place in its run, or throws UsageError naming who
  /// holds it (run_lobby.hpp); an agent waits for one that may be dead.
  void claim_the_place(const NodeOptions& options, const Reader& runs, const Reader& statuses);
  /// When a peer's loss noticed at lost_at stands: a loss noticed just after
  /// this process was frozen stands only if the peer does not come back.
  LossReview review_loss(PeerClock::time_point lost_at) const;
  /// Whether this process was frozen for long enough that its peers may
  /// have dropped it, and has not told its participant yet (once a freeze).
  bool just_resumed();

  std::string name_;
  std::string origin_;
  Role role_;
  int id_;
  std::uint32_t incarnation_;
  double lease_;
  int domain_;
  std::mutex mutex_;
  std::unique_lock<std::mutex> lock_;  ///< held by the node's thread between waits
  NodeConfig config_;                  ///< the options resolved, once
  StepScheduling scheduling_;          ///< before the participant: its threads inherit the policy
  std::unique_ptr<Participant> participant_;
  std::atomic<bool> shutdown_{false};  ///< set by the signal thread
  FreezeWatch freeze_;
  FreezeWatch::Clock::time_point resumed_from_{};  ///< the start of the latest freeze the participant was told of
  PeerTable peers_;
  std::string run_id_;
  RunLobby lobby_;                                                 ///< the runs announced on the domain
  std::optional<RunAnnouncement> run_;                             ///< this process's run, as its holder announced it
  std::set<std::tuple<Role, int, std::uint32_t>> statuses_heard_;  ///< the live status instances
  PlaceWatch place_;                                               ///< another process of this one's place, found late
  std::string digest_;                                             ///< of this process's scenario (none for kLauncher)
  std::vector<std::unique_ptr<Reader>> readers_;                   ///< deleted after the listeners are stopped
  std::vector<Reader*> batched_;
  std::vector<const Reader*> listened_;  ///< kListener readers: the reaction runs after them
  std::function<void()> reaction_;
  std::vector<std::function<void()>> after_pump_;
  std::function<void(const StatusMessage&, const SampleInfo&)> status_hook_;
  std::exception_ptr listener_failure_;
  ShutdownSignals* signals_;
  std::optional<Publication<StatusMessage>>
      status_;  ///< with a liveliness lease: the others notice when this process dies
};

/// Throws std::runtime_error naming the first difference between the run
/// the supervisor announced and this process's own scenario and clock.
void check_run_info(const RunAnnouncement& run, const Scenario& scenario, ClockMode clock, const std::string& who);

}  // namespace barsim::dds
