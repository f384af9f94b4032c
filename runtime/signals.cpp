#include "runtime/signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>

namespace barsim::dds {
namespace {

// Wakes the sigwait thread at destruction; never delivered otherwise.
constexpr int kStopSignal = SIGUSR2;

}  // namespace

ShutdownSignals::ShutdownSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  sigaddset(&set_, kStopSignal);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  thread_ = std::thread([this] { run(); });
}

ShutdownSignals::~ShutdownSignals() {
  pthread_kill(thread_.native_handle(), kStopSignal);
  thread_.join();
}

void ShutdownSignals::attach(GuardCondition& guard) {
  std::lock_guard lock(mutex_);
  guards_.push_back(&guard);
  if (received_.load() != 0) guard.trigger();
}

void ShutdownSignals::detach(GuardCondition& guard) {
  std::lock_guard lock(mutex_);
  std::erase(guards_, &guard);
}

void ShutdownSignals::run() {
  for (;;) {
    int signal = 0;
    if (sigwait(&set_, &signal) != 0 || signal == kStopSignal) return;
    if (received_.exchange(signal) != 0) _exit(128 + signal);  // a second signal: stop now
    std::lock_guard lock(mutex_);
    for (GuardCondition* g : guards_) {
      try {
        g->trigger();
      } catch (const DdsError&) {
        // The domain is being torn down; the process is on its way out anyway.
      }
    }
  }
}

}  // namespace barsim::dds
