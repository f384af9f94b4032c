// Wall-clock bounds on waits: expiry, what is left, restart, huge bounds.
#include "runtime/protocol/watchdog.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace barsim::dds {
namespace {

using namespace std::chrono_literals;

TEST(Watchdog, ExpiresAfterItsBoundAndRestarts) {
  Watchdog w(0.05);
  EXPECT_FALSE(w.expired());
  EXPECT_GT(w.remaining(), 0.0);
  EXPECT_LE(w.remaining(), 0.05);
  EXPECT_EQ(w.bound(), 0.05);
  std::this_thread::sleep_for(60ms);
  EXPECT_TRUE(w.expired());
  EXPECT_EQ(w.remaining(), 0.0) << "never negative";
  w.restart();
  EXPECT_FALSE(w.expired());
  EXPECT_GT(w.remaining(), 0.03);
}

TEST(Watchdog, AZeroBoundHasExpiredAndAHugeOneNeverOverflows) {
  EXPECT_TRUE(Watchdog(0.0).expired());
  const Watchdog forever(1e300);  // clamped to 1e9 s
  EXPECT_FALSE(forever.expired());
  EXPECT_GT(forever.remaining(), 1e8);
}

}  // namespace
}  // namespace barsim::dds
