// What every node does in a run, written once: the follow loop (a watchdog
// restarted on progress or while the run is held, the shutdown check, the
// pump) and the driver of a node's lifecycle, in the style of ros2_control's
// lifecycle nodes: on_start (configure and activate: join the run), on_follow
// (the node's part), on_done (complete it) or on_end (clean up after a
// failure); the driver publishes the final status and leaves in the order of
// docs/runtime.md ("How a run ends"). Neither names the middleware; both are
// unit-tested with fakes of the node.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/watchdog.hpp"

namespace barsim::dds {

/// A follow loop's wall-clock bounds [s].
struct FollowBounds {
  double first;  ///< until the first progress (the others may still be starting)
  double then;   ///< between two progresses
  double poll;   ///< the longest pump
};

/// The follow loop's watchdog: it restarts, with the `then` bound, whenever
/// the progress it watches changes or the run is held (a paused run waits
/// for someone else's bound, not a stall of its own).
class ProgressWatchdog {
 public:
  ProgressWatchdog(const FollowBounds& bounds, std::int64_t progress)
      : then_(bounds.then), watchdog_(bounds.first), seen_(progress) {}
  void observe(std::int64_t progress, bool held) {
    if (progress == seen_ && !held) return;
    seen_ = progress;
    watchdog_ = Watchdog(then_);
  }
  bool expired() const { return watchdog_.expired(); }
  double bound() const { return watchdog_.bound(); }
  double remaining() const { return watchdog_.remaining(); }

 private:
  double then_;
  Watchdog watchdog_;
  std::int64_t seen_;
};

/// The follow loop of every node. Until turn.done(): turn.before_pump()
/// (checks what the node must not survive, and acts: grants, resends),
/// Interrupted on a signal, WatchdogExpired "<name>: <turn.stall(bound)>" once
/// the watchdog on turn.progress() and turn.held() expires, then a pump of at
/// most bounds.poll seconds and turn.after_pump(). Host is the node (name(),
/// shutdown_requested(), pump()).
template <typename Host, typename Turn>
void follow(Host& host, const FollowBounds& bounds, Turn& turn) {
  ProgressWatchdog watchdog(bounds, turn.progress());
  while (!turn.done()) {
    turn.before_pump();
    if (host.shutdown_requested()) throw Interrupted(host.name() + ": interrupted");
    watchdog.observe(turn.progress(), turn.held());
    if (watchdog.expired()) throw WatchdogExpired(host.name() + ": " + turn.stall(watchdog.bound()));
    host.pump(std::min(bounds.poll, watchdog.remaining()));
    turn.after_pump();
  }
}

/// A process that takes no part in the run (an agent refused its vehicle):
/// it leaves without a final status, which belongs to the process that does.
class Withdrawn : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A process that finds its place in the run taken (another run holds its
/// run id, or a live process its role): it leaves without a status, and
/// exits as for arguments it cannot use (run_main: 2).
class PlaceTaken : public Withdrawn {
 public:
  using Withdrawn::Withdrawn;
};

/// The run stopped on a physical fault: the final status is STOPPED with
/// `reason` (what() says it for the process's own log).
class Stopped : public std::runtime_error {
 public:
  Stopped(const std::string& what, std::string reason) : std::runtime_error(what), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// Whom a process waits for before it exits.
enum class Departure {
  kAtOnce,
  kAfterTheSupervisor,  ///< until the supervisor's process has left (plant, agents, recorder)
  kAfterTheRecorder,    ///< until the recorder reported its final status (the supervisor, when the run failed)
};

/// Where a node leaves, once after success and once after a failure or a
/// stop. After an interruption every process leaves at once (the others are
/// being stopped too).
struct Departures {
  Departure after_done;
  Departure after_failure;
};

/// A node's part in a run, in the order drive() calls it.
class Lifecycle {
 public:
  virtual ~Lifecycle() = default;
  /// Joins the run: waits for the others, checks the run info, says READY.
  virtual void on_start() = 0;
  /// The node's part of the run (its follow loop).
  virtual void on_follow() = 0;
  /// Completes it (acknowledgements, files); returns the DONE status's
  /// message. Throws when the run cannot count as a success after all.
  virtual std::string on_done() = 0;
  /// Before a FAILED, STOPPED or INTERRUPTED status: the node's own
  /// clean-up, knowing what ended the run.
  virtual void on_end(Phase phase, const std::exception& why) = 0;
  /// The step the final status reports.
  virtual std::int64_t step() const = 0;
};

/// The run did not complete although this process did its part (DONE): its
/// exit status says so, as summary.json does (docs/runtime.md, "How a run ends").
class RunIncomplete : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What drive() needs of the node.
class LifecycleHost {
 public:
  virtual ~LifecycleHost() = default;
  virtual void publish_status(Phase phase, std::int64_t step, const std::string& message) = 0;
  /// Waits (bounded) as the departure says; never throws.
  virtual void depart(Departure departure) noexcept = 0;
  /// After DONE and the departure: throws RunIncomplete unless the run
  /// completed (the process that judges it, the recorder, said so).
  virtual void confirm_the_run_completed() = 0;
};

/// Runs a node's lifecycle to its end: DONE, the departure after success,
/// and the run's own outcome (RunIncomplete when it did not complete); on
/// Interrupted, INTERRUPTED; on Stopped, STOPPED and the departure after a
/// failure; on Withdrawn, no status; on anything else, FAILED with what() and
/// the departure after a failure. on_end runs before every status but DONE.
/// Rethrows what ended the run (main turns it into the exit status).
void drive(LifecycleHost& host, Lifecycle& lifecycle, const Departures& departures);

}  // namespace barsim::dds
