// SIGINT and SIGTERM only set a guard condition. The signals are blocked in
// every thread (construct this before any DDS entity, so Cyclone's threads
// inherit the mask) and a dedicated thread takes them with sigwait() and
// triggers the guards attached to it. A second signal ends the process
// at once.
#pragma once

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>
#include <vector>

#include "runtime/cyclone.hpp"

namespace barsim::dds {

class ShutdownSignals {
 public:
  ShutdownSignals();
  ~ShutdownSignals();
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  /// Triggers this guard on the first signal (at once if one already came).
  void attach(GuardCondition& guard);
  /// Forgets a guard (before it is deleted).
  void detach(GuardCondition& guard);
  /// The first signal received, 0 if none.
  int received() const { return received_.load(); }

 private:
  void run();

  sigset_t set_{};
  std::atomic<int> received_{0};
  std::mutex mutex_;
  std::vector<GuardCondition*> guards_;
  std::thread thread_;
};

}  // namespace barsim::dds
