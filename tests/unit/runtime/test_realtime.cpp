// runtime/realtime: the pacer's absolute deadlines, and the step's scheduling
// given to a thread: SCHED_FIFO for hard real time (or refused with one message
// when the privilege is missing), SCHED_BATCH for a lockstep step.
#include "runtime/process/realtime.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace barsim::dds {
namespace {

TEST(Pacer, NeverReturnsBeforeTheDeadlineAndSaysHowLate) {
  const Pacer pacer(50'000);
  for (const std::int64_t ahead : {-1'000'000, 0, 20'000, 300'000, 2'000'000}) {  // [ns]: past, now, near, far
    const std::int64_t deadline = Pacer::now_ns() + ahead;
    const std::int64_t late = pacer.wait_until(deadline);
    const std::int64_t after = Pacer::now_ns();
    EXPECT_GE(late, 0) << ahead;
    EXPECT_GE(after, deadline) << ahead;
    EXPECT_LE(deadline + late, after) << "the lateness is measured when it returned";
  }
}

TEST(Pacer, DeadlinesAreAbsoluteSoALateOneDoesNotShiftTheNext) {
  const Pacer pacer;
  const std::int64_t start = Pacer::now_ns(), period = 1'000'000;
  pacer.wait_until(start + period);
  Pacer::sleep_until(start + 3 * period + period / 2);  // a step overran past the next two deadlines
  EXPECT_GT(pacer.wait_until(start + 2 * period), 0);   // late: returns at once
  pacer.wait_until(start + 4 * period);
  const std::int64_t at = Pacer::now_ns();
  EXPECT_GE(at, start + 4 * period);  // the deadline after is where it always was
}

TEST(StepScheduling, PriorityZeroOutsideALockstepStepLeavesTheThreadAlone) {
  std::thread([] {
    const StepScheduling normal(0, false, "test");
    EXPECT_EQ(normal.policy(), StepScheduling::Policy::kNormal);
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
    EXPECT_TRUE(normal.granted());
  }).join();
}

TEST(StepScheduling, ALockstepStepRunsBatchAndTheThreadsItMakesInheritIt) {
  std::thread([] {
    testing::internal::CaptureStderr();
    StepScheduling batch(0, true, "test");  // no privilege needed
    EXPECT_EQ(batch.policy(), StepScheduling::Policy::kBatch);
    EXPECT_EQ(sched_getscheduler(0), SCHED_BATCH);
    int inherited = -1;
    std::thread([&] { inherited = sched_getscheduler(0); }).join();  // as the middleware's threads are made
    EXPECT_EQ(inherited, SCHED_BATCH);
    EXPECT_TRUE(batch.granted());
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  }).join();
}

TEST(StepScheduling, AThreadMadeBeforeTakesBatchInItsFirstCallback) {
  std::thread([] {
    StepScheduling batch(0, true, "test");
    int policy = -1;
    std::thread([&] {
      sched_param param{};
      ASSERT_EQ(pthread_setschedparam(pthread_self(), SCHED_OTHER, &param), 0);  // a policy of its own
      batch.apply_to_this_thread();
      policy = sched_getscheduler(0);
    }).join();
    EXPECT_EQ(policy, SCHED_BATCH);
  }).join();
}

TEST(StepScheduling, APriorityWinsOverBatch) {
  std::thread([] {
    testing::internal::CaptureStderr();
    const StepScheduling rt(10, true, "test");
    testing::internal::GetCapturedStderr();
    EXPECT_EQ(rt.policy(), StepScheduling::Policy::kFifo);
    EXPECT_EQ(sched_getscheduler(0), rt.granted() ? SCHED_FIFO : SCHED_OTHER);
    munlockall();
  }).join();
}

TEST(StepScheduling, AThreadGetsFifoAtThePriorityOrItIsRefusedOnce) {
  std::thread([] {
    testing::internal::CaptureStderr();
    StepScheduling rt(10, false, "test");
    std::thread([&] { rt.apply_to_this_thread(); }).join();  // a delivery thread's first callback
    const std::string said = testing::internal::GetCapturedStderr();
    if (rt.granted()) {
      sched_param param{};
      int policy = 0;
      ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(param.sched_priority, 10);
      EXPECT_EQ(said, "");
    } else {  // without CAP_SYS_NICE (not as CI runs): said once, for all the threads
      EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
      EXPECT_NE(said.find("test: --rt-priority 10:"), std::string::npos) << said;
      EXPECT_EQ(said.find("--rt-priority", said.find("--rt-priority") + 1), std::string::npos) << said;
    }
    munlockall();
  }).join();
}

/// The scheduling policies of this process's threads (field 41 of /proc/self/task/TID/stat).
std::vector<int> thread_policies() {
  std::vector<int> policies;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    std::stringstream text;
    text << in.rdbuf();
    std::istringstream fields(text.str().substr(text.str().rfind(')') + 2));
    std::string field;
    for (int k = 3; k <= 41 && fields >> field; ++k) {}
    policies.push_back(std::stoi(field));
  }
  return policies;
}

TEST(IdlePoller, PollsEveryCpuAtTheLowestPriorityUntilItIsDestroyed) {
  const auto idle_threads = [] {
    const std::vector<int> p = thread_policies();
    return std::count(p.begin(), p.end(), SCHED_IDLE);
  };
  {
    const IdlePoller off(false);
    EXPECT_EQ(off.threads(), 0u);
  }
  {
    const IdlePoller poller(true);
    EXPECT_EQ(poller.threads(), std::max(1u, std::thread::hardware_concurrency()));
    for (int k = 0; k < 200 && idle_threads() < static_cast<long>(poller.threads()); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // until each poller has set its policy
    }
    EXPECT_EQ(idle_threads(), static_cast<long>(poller.threads()));
  }
  EXPECT_EQ(idle_threads(), 0);  // joined
}

}  // namespace
}  // namespace barsim::dds
