#include "runtime/process/freeze_watch.hpp"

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
  const Clock::time_point now = Clock::now();
  if (now - previous_ > threshold_) return Freeze{now, now - previous_};
  return last_;
}

bool FreezeWatch::explains(const Freeze& freeze, Clock::time_point noticed, Clock::duration within) {
  return noticed >= freeze.ended - freeze.length && noticed <= freeze.ended + within;
}

void FreezeWatch::run() {
  std::unique_lock lock(mutex_);
  previous_ = Clock::now();
  while (!stop_.wait_for(lock, kTick, [this] { return stopping_; })) {
    // CLOCK_MONOTONIC keeps counting while the process is stopped, so the
    // time between two wake-ups includes the freeze.
    const Clock::time_point now = Clock::now();
    if (now - previous_ > threshold_) last_ = Freeze{now, now - previous_};
    previous_ = now;
  }
}

}  // namespace barsim::dds
