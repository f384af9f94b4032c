#include "runtime/process/realtime.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace barsim::dds {
namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

timespec timespec_of(std::int64_t ns) {
  return {static_cast<time_t>(ns / kNanosecondsPerSecond), static_cast<long>(ns % kNanosecondsPerSecond)};
}

/// Touches a stack reserve, so that the pages a step may use are mapped (and
/// locked) before the run instead of faulting in during it.
void touch_stack() {
  constexpr std::size_t kReserve = 256 * 1024;
  unsigned char reserve[kReserve];
  std::memset(reserve, 0, sizeof reserve);
  asm volatile("" : : "r"(reserve) : "memory");  // the writes are kept: the pages are touched
}

thread_local bool this_thread_done = false;

}  // namespace

StepScheduling::StepScheduling(int priority, bool lockstep_step, std::string who)
    : priority_(std::max(priority, 0)),
      policy_(priority_ > 0   ? Policy::kFifo
              : lockstep_step ? Policy::kBatch
                              : Policy::kNormal),
      who_(std::move(who)) {
  if (policy_ == Policy::kFifo) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) refused("mlockall", errno);
    touch_stack();
  }
  apply_to_this_thread();
}

void StepScheduling::refused(const std::string& what, int error) {
  granted_.store(false);
  if (said_.exchange(true)) return;
  if (policy_ == Policy::kFifo) {
    fmt::print(stderr,
               "{}: --rt-priority {}: {} refused ({}): running without it (docs/runtime.md, \"Hard real time\")\n",
               who_, priority_, what, std::strerror(error));
  } else {
    fmt::print(stderr, "{}: {} refused ({}): running on the normal scheduler (docs/runtime.md, \"Time\")\n", who_, what,
               std::strerror(error));
  }
}

void StepScheduling::apply_to_this_thread() {
  if (policy_ == Policy::kNormal || this_thread_done) return;
  this_thread_done = true;
  const bool fifo = policy_ == Policy::kFifo;
  sched_param param{};
  param.sched_priority = priority_;  // 0 for SCHED_BATCH
  if (const int error = pthread_setschedparam(pthread_self(), fifo ? SCHED_FIFO : SCHED_BATCH, &param); error != 0) {
    refused(fifo ? fmt::format("SCHED_FIFO at {}", priority_) : std::string("SCHED_BATCH"), error);
  }
}

IdlePoller::IdlePoller(bool enabled) {
  if (!enabled) return;
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned cpu = 0; cpu < cpus; ++cpu) {
    threads_.emplace_back([this, cpu] {
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(cpu, &one);
      pthread_setaffinity_np(pthread_self(), sizeof one, &one);  // one poller per CPU (best effort)
      sched_param param{};
      pthread_setschedparam(pthread_self(), SCHED_IDLE, &param);  // below every other thread
      while (!stop_.load(std::memory_order_relaxed)) {
#if defined(__x86_64__)
        __builtin_ia32_pause();  // a spin-wait hint to the CPU
#endif
      }
    });
  }
}

IdlePoller::~IdlePoller() {
  stop_.store(true);
  for (std::thread& t : threads_) t.join();
}

std::int64_t Pacer::now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNanosecondsPerSecond + t.tv_nsec;
}

void Pacer::sleep_until(std::int64_t until_ns) {
  const timespec until = timespec_of(until_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {}
}

std::int64_t Pacer::wait_until(std::int64_t deadline_ns) const {
  if (now_ns() < deadline_ns - spin_ns_) sleep_until(deadline_ns - spin_ns_);
  std::int64_t now = now_ns();
  while (now < deadline_ns) now = now_ns();
  return now - deadline_ns;
}

}  // namespace barsim::dds
