// SIGINT and SIGTERM only set a guard. The signals are blocked in every
// thread (construct this before any middleware entity, so the middleware's
// threads inherit the mask) and a dedicated thread takes them with sigwait()
// and calls the wake-ups attached to it (a node's sets its guard and wakes
// its participant). A second signal ends the process at once.
#pragma once

#include <atomic>
#include <csignal>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

namespace barsim::dds {

class ShutdownSignals {
 public:
  ShutdownSignals();
  ~ShutdownSignals();
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  /// Calls wake (on the signal thread) at the first signal, at once if one
  /// already came; owner names it for detach(). wake must not block.
  void attach(const void* owner, std::function<void()> wake);
  /// Forgets owner's wake-up (before what it wakes is deleted).
  void detach(const void* owner);
  /// The first signal received, 0 if none.
  int received() const { return received_.load(); }

 private:
  void run();

  sigset_t set_{};
  std::atomic<int> received_{0};
  std::mutex mutex_;
  std::map<const void*, std::function<void()>> wakes_;
  std::thread thread_;
};

}  // namespace barsim::dds
