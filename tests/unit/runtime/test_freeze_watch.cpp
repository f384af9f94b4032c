#include "runtime/process/freeze_watch.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace barsim::dds {
namespace {

using namespace std::chrono_literals;
using Clock = FreezeWatch::Clock;

// The watch's thread may wake well after the process resumed (a loaded
// machine), while the thread that hears a peer's lease lapse runs first: the
// freeze spans from the watch's last wake-up before it to the first after it,
// and a loss noticed anywhere in that span or within a lease after it is the
// freeze's doing (a CI run's recorder blamed the live plant so).
TEST(FreezeWatch, AFreezeExplainsALossNoticedFromItsStartToALeaseAfterTheWatchSawItEnd) {
  const Clock::time_point before = Clock::now();              // the watch's last wake-up before the freeze
  const FreezeWatch::Freeze freeze{before + 3200ms, 3200ms};  // it woke 200 ms after the process resumed at +3 s
  EXPECT_TRUE(FreezeWatch::explains(freeze, before + 3010ms, 1s)) << "noticed at once on resuming";
  EXPECT_TRUE(FreezeWatch::explains(freeze, before + 4100ms, 1s));
  EXPECT_FALSE(FreezeWatch::explains(freeze, before + 4300ms, 1s)) << "more than a lease after it";
  EXPECT_FALSE(FreezeWatch::explains(freeze, before - 10ms, 1s)) << "before it";
}

TEST(FreezeWatch, AProcessThatRunsHasNoFreeze) {
  FreezeWatch watch;
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(watch.last().has_value());
}

}  // namespace
}  // namespace barsim::dds
