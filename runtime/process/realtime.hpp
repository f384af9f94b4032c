// What a process needs to keep a hard period (docs/runtime.md, "Hard real
// time"): SCHED_FIFO for the threads that carry the step (SCHED_BATCH for a
// lockstep step, which wants throughput instead), memory locked and touched
// before the run, and a pacer that waits for absolute deadlines on
// CLOCK_MONOTONIC (sleeping until a little before, spinning the rest), so
// that a late step never shifts the deadlines after it. No middleware here.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace barsim::dds {

/// How a process schedules the threads that carry the step: the calling
/// thread takes the policy, and the threads it creates afterwards (the
/// middleware's) inherit it (docs/runtime.md, "Time" and "Hard real time").
/// - priority N > 0 (hard real time): the process's memory is locked (now and
///   later), a stack reserve touched, and the thread gets SCHED_FIFO at N.
/// - priority 0 and a lockstep step: SCHED_BATCH, the normal scheduler without
///   wake-up preemption. A thread that wakes another (the plant writing the
///   state to each agent) runs on until it blocks instead of yielding its CPU
///   to the thread it woke, so the plant sends both states before an agent
///   takes its CPU (docs/performance.md, "Lockstep at the exchange's limit").
/// - otherwise the normal scheduler, untouched.
/// Where the policy is refused, it says so once on stderr and the process
/// runs as it would without it.
class StepScheduling {
 public:
  enum class Policy { kNormal, kBatch, kFifo };

  /// lockstep_step: the process carries a lockstep step (the plant, an agent).
  /// who names the process in the message of a refusal.
  StepScheduling(int priority, bool lockstep_step, std::string who);
  StepScheduling(const StepScheduling&) = delete;
  StepScheduling& operator=(const StepScheduling&) = delete;

  Policy policy() const { return policy_; }
  int priority() const { return priority_; }
  /// Gives the calling thread the policy, once per thread: a delivery thread
  /// the middleware made before, or with a policy of its own, calls it from
  /// its first callback. Any thread may call it.
  void apply_to_this_thread();
  /// Whether every thread that asked got the policy.
  bool granted() const { return granted_.load(); }

 private:
  void refused(const std::string& what, int error);

  int priority_;
  Policy policy_;
  std::string who_;
  std::atomic<bool> granted_{true};
  std::atomic<bool> said_{false};
};

/// Keeps every CPU busy at the lowest priority (SCHED_IDLE) while it lives,
/// as `idle=poll` would: any other thread that wakes preempts a poller at
/// once, but the CPU never halts, and waking a halted virtual CPU is what
/// makes wake-ups late on a VM (docs/performance.md, "Hard real time"). It
/// costs every idle cycle of every CPU.
class IdlePoller {
 public:
  /// enabled false: no thread.
  explicit IdlePoller(bool enabled);
  ~IdlePoller();
  IdlePoller(const IdlePoller&) = delete;
  IdlePoller& operator=(const IdlePoller&) = delete;

  std::size_t threads() const { return threads_.size(); }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

/// Absolute deadlines on CLOCK_MONOTONIC.
class Pacer {
 public:
  /// spin_ns: the stretch before each deadline spent spinning, not sleeping.
  explicit Pacer(std::int64_t spin_ns = 100'000) : spin_ns_(spin_ns) {}

  /// CLOCK_MONOTONIC now [ns].
  static std::int64_t now_ns();
  /// Sleeps until spin_ns before the deadline (clock_nanosleep, TIMER_ABSTIME),
  /// then spins to it. Returns how late it returned [ns] (>= 0).
  std::int64_t wait_until(std::int64_t deadline_ns) const;
  /// Sleeps (absolute, TIMER_ABSTIME) until `until_ns`, without spinning.
  static void sleep_until(std::int64_t until_ns);
  std::int64_t spin_ns() const { return spin_ns_; }
  /// When a realtime step's waits on the middleware end: 0.5 ms before its
  /// deadline, or half a period for a shorter one. Such a wait may overshoot
  /// its timeout by a scheduling latency; wait_until() sleeps and spins the rest.
  static std::int64_t end_of_waits(std::int64_t deadline_ns, std::int64_t period_ns) {
    return deadline_ns - std::min<std::int64_t>(kWaitMargin_ns, period_ns / 2);
  }

 private:
  static constexpr std::int64_t kWaitMargin_ns = 500'000;
  std::int64_t spin_ns_;
};

}  // namespace barsim::dds
