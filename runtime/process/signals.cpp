#include "runtime/process/signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <exception>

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

void ShutdownSignals::attach(const void* owner, std::function<void()> wake) {
  std::lock_guard lock(mutex_);
  if (received_.load() != 0) wake();
  wakes_.insert_or_assign(owner, std::move(wake));
}

void ShutdownSignals::detach(const void* owner) {
  std::lock_guard lock(mutex_);
  wakes_.erase(owner);
}

void ShutdownSignals::run() {
  for (;;) {
    int signal = 0;
    if (sigwait(&set_, &signal) != 0 || signal == kStopSignal) return;
    if (received_.exchange(signal) != 0) _exit(128 + signal);  // a second signal: stop now
    std::lock_guard lock(mutex_);
    for (const auto& [owner, wake] : wakes_) {
      try {
        wake();
      } catch (const std::exception&) {
        // The middleware is being torn down; the process is on its way out anyway.
      }
    }
  }
}

}  // namespace barsim::dds
