#include "runtime/freeze_watch.hpp"

namespace barsim::dds {
namespace {

constexpr auto kTick = std::chrono::milliseconds(10);

}  // namespace

FreezeWatch::FreezeWatch(Clock::duration threshold) : threshold_(threshold), thread_([this] { run(); }) {}

FreezeWatch::~FreezeWatch() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  stop_.notify_all();
  thread_.join();
}

std::optional<FreezeWatch::Freeze> FreezeWatch::last() const {
  std::lock_guard lock(mutex_);
  return last_;
}

void FreezeWatch::run() {
  std::unique_lock lock(mutex_);
  Clock::time_point previous = Clock::now();
  while (!stop_.wait_for(lock, kTick, [this] { return stopping_; })) {
    // CLOCK_MONOTONIC keeps counting while the process is stopped, so the
    // time between two wake-ups includes the freeze.
    const Clock::time_point now = Clock::now();
    if (now - previous > threshold_) last_ = Freeze{now, now - previous};
    previous = now;
  }
}

}  // namespace barsim::dds
