// Whether this process itself stopped running for a while: SIGSTOP, a
// debugger, a paused container or a suspended laptop. A process that resumes
// after such a freeze finds every peer's lease lapsed in its own DDS view
// although the peers are alive; it must not blame them. A thread that wakes
// every few milliseconds notices the gap in its own wake-ups.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace barsim::dds {

class FreezeWatch {
 public:
  using Clock = std::chrono::steady_clock;

  struct Freeze {
    Clock::time_point ended;
    Clock::duration length;
  };

  /// A gap longer than threshold between two wake-ups counts as a freeze.
  explicit FreezeWatch(Clock::duration threshold = std::chrono::milliseconds(250));
  ~FreezeWatch();
  FreezeWatch(const FreezeWatch&) = delete;
  FreezeWatch& operator=(const FreezeWatch&) = delete;

  /// The latest freeze, if there was one; also one the watch's thread has
  /// not woken from yet (a caller that runs first after a freeze sees it).
  std::optional<Freeze> last() const;
  /// Whether a loss noticed at `noticed` is freeze's doing: from the watch's
  /// last wake-up before it to `within` after the first one after it.
  static bool explains(const Freeze& freeze, Clock::time_point noticed, Clock::duration within);

 private:
  void run();

  Clock::duration threshold_;
  mutable std::mutex mutex_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::optional<Freeze> last_;
  Clock::time_point previous_ = Clock::now();  ///< the thread's latest wake-up
  std::thread thread_;
};

}  // namespace barsim::dds
