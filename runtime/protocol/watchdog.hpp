// Wall-clock bounds on waits. Sim-time logic never sleeps; every wait for
// another participant is bounded by a watchdog that ends in a clear error.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>

namespace barsim::dds {

/// Thrown when a wait for another participant exceeds its bound.
class WatchdogExpired : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown when a shutdown signal interrupts a wait.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Watchdog(double seconds) : seconds_(seconds), deadline_(Clock::now() + to_duration(seconds)) {}
  /// Seconds left (0 once expired).
  double remaining() const;
  bool expired() const { return Clock::now() >= deadline_; }
  double bound() const { return seconds_; }
  void restart() { deadline_ = Clock::now() + to_duration(seconds_); }

 private:
  static Clock::duration to_duration(double seconds);
  double seconds_;
  Clock::time_point deadline_;
};

}  // namespace barsim::dds
