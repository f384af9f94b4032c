// The lifecycle every node shares, with fakes of the node: the statuses and
// departures drive() gives each way a run ends, and the follow loop's
// watchdog, shutdown check and pumping.
#include "runtime/protocol/lifecycle.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace barsim::dds {
namespace {

struct Published {
  Phase phase;
  std::int64_t step;
  std::string message;
};

class FakeHost final : public LifecycleHost {
 public:
  void publish_status(Phase phase, std::int64_t step, const std::string& message) override {
    log.push_back("status");
    statuses.push_back({phase, step, message});
  }
  void depart(Departure departure) noexcept override {
    log.push_back("depart");
    departures.push_back(departure);
  }
  void confirm_the_run_completed() override {
    log.push_back("confirm");
    if (!run_completed) throw RunIncomplete("agent 1: the run did not complete: the recorder failed: disk full");
  }
  bool run_completed = true;
  std::vector<std::string> log;
  std::vector<Published> statuses;
  std::vector<Departure> departures;
};

class FakeNode final : public Lifecycle {
 public:
  void on_start() override { log.push_back("start"); }
  void on_follow() override {
    log.push_back("follow");
    if (follow_throws) follow_throws();
  }
  std::string on_done() override {
    log.push_back("done");
    if (done_throws) done_throws();
    return "done at step 9";
  }
  void on_end(Phase phase, const std::exception& why) override {
    log.push_back("end");
    ended = phase;
    ended_by = why.what();
  }
  std::int64_t step() const override { return 9; }
  std::function<void()> follow_throws;
  std::function<void()> done_throws;
  std::vector<std::string> log;
  std::optional<Phase> ended;
  std::string ended_by;
};

constexpr Departures kAgent{Departure::kAfterTheSupervisor, Departure::kAfterTheSupervisor};
constexpr Departures kSupervisor{Departure::kAtOnce, Departure::kAfterTheRecorder};

TEST(Lifecycle, ASuccessSaysDoneThenLeavesAsAfterSuccess) {
  FakeHost host;
  FakeNode node;
  drive(host, node, kSupervisor);
  EXPECT_EQ(node.log, (std::vector<std::string>{"start", "follow", "done"}));
  ASSERT_EQ(host.statuses.size(), 1u);
  EXPECT_EQ(host.statuses[0].phase, Phase::kDone);
  EXPECT_EQ(host.statuses[0].step, 9);
  EXPECT_EQ(host.statuses[0].message, "done at step 9");
  EXPECT_EQ(host.departures, (std::vector<Departure>{Departure::kAtOnce}));
  EXPECT_EQ(host.log, (std::vector<std::string>{"status", "depart", "confirm"}));
  EXPECT_FALSE(node.ended);
}

TEST(Lifecycle, ARunThatDidNotCompleteAfterThisProcessWasDoneThrowsWithNoOtherStatus) {
  FakeHost host;
  host.run_completed = false;
  FakeNode node;
  EXPECT_THROW(drive(host, node, kAgent), RunIncomplete);
  ASSERT_EQ(host.statuses.size(), 1u);
  EXPECT_EQ(host.statuses[0].phase, Phase::kDone);  // its own part was done; its exit status says the rest
  EXPECT_EQ(host.log, (std::vector<std::string>{"status", "depart", "confirm"}));
  EXPECT_FALSE(node.ended);
}

TEST(Lifecycle, AFailureCleansUpSaysFailedLeavesAsAfterFailureAndIsRethrown) {
  FakeHost host;
  FakeNode node;
  node.follow_throws = [] { throw WatchdogExpired("agent 1: no state from the plant within 20 s"); };
  EXPECT_THROW(drive(host, node, kSupervisor), WatchdogExpired);
  EXPECT_EQ(node.ended, Phase::kFailed);
  EXPECT_EQ(node.ended_by, "agent 1: no state from the plant within 20 s");
  ASSERT_EQ(host.statuses.size(), 1u);
  EXPECT_EQ(host.statuses[0].phase, Phase::kFailed);
  EXPECT_EQ(host.statuses[0].message, "agent 1: no state from the plant within 20 s");
  EXPECT_EQ(host.departures, (std::vector<Departure>{Departure::kAfterTheRecorder}));
  EXPECT_EQ(host.log, (std::vector<std::string>{"status", "depart"}));
}

TEST(Lifecycle, ARunThatCannotCountAsASuccessFailsInOnDone) {
  FakeHost host;
  FakeNode node;
  node.done_throws = [] { throw std::runtime_error("plant: the recorder confirmed rows 0 to 99 of 130"); };
  EXPECT_THROW(drive(host, node, kAgent), std::runtime_error);
  ASSERT_EQ(host.statuses.size(), 1u);  // never DONE
  EXPECT_EQ(host.statuses[0].phase, Phase::kFailed);
  EXPECT_EQ(node.ended, Phase::kFailed);
}

TEST(Lifecycle, AnInterruptionSaysSoAndLeavesAtOnce) {
  FakeHost host;
  FakeNode node;
  node.follow_throws = [] { throw Interrupted("plant: interrupted"); };
  EXPECT_THROW(drive(host, node, kAgent), Interrupted);
  ASSERT_EQ(host.statuses.size(), 1u);
  EXPECT_EQ(host.statuses[0].phase, Phase::kInterrupted);
  EXPECT_EQ(host.departures, (std::vector<Departure>{Departure::kAtOnce}));
  EXPECT_EQ(node.ended, Phase::kInterrupted);
}

TEST(Lifecycle, APhysicalStopSaysStoppedWithItsReason) {
  FakeHost host;
  FakeNode node;
  node.follow_throws = [] { throw Stopped("plant: cable 2 went slack at t = 3 s", "cable 2 went slack at t = 3 s"); };
  EXPECT_THROW(drive(host, node, kAgent), Stopped);
  ASSERT_EQ(host.statuses.size(), 1u);
  EXPECT_EQ(host.statuses[0].phase, Phase::kStopped);
  EXPECT_EQ(host.statuses[0].message, "cable 2 went slack at t = 3 s");
  EXPECT_EQ(host.departures, (std::vector<Departure>{Departure::kAfterTheSupervisor}));
}

TEST(Lifecycle, AWithdrawnProcessLeavesNoStatus) {
  FakeHost host;
  FakeNode node;
  node.follow_throws = [] { throw Withdrawn("agent 2: vehicle 2 is flown by agent 7@host"); };
  EXPECT_THROW(drive(host, node, kAgent), Withdrawn);
  EXPECT_TRUE(host.statuses.empty());
  EXPECT_TRUE(host.departures.empty());
  EXPECT_FALSE(node.ended);
}

/// A node whose pump advances a counter, as arriving data would.
struct FollowHost {
  std::string name() const { return "agent 1"; }
  bool shutdown_requested() const { return shutdown_after >= 0 && pumps >= shutdown_after; }
  void pump(double timeout) {
    ++pumps;
    longest = std::max(longest, timeout);
    if (advances) ++progress;
  }
  int pumps = 0;
  int shutdown_after = -1;
  bool advances = true;
  std::int64_t progress = 0;
  double longest = 0.0;
};

struct CountingTurn {
  FollowHost& host;
  std::int64_t until;
  bool held_ = false;
  int checks = 0;
  int after = 0;
  bool done() const { return host.progress >= until; }
  void before_pump() { ++checks; }
  std::int64_t progress() const { return host.progress; }
  bool held() const { return held_; }
  std::string stall(double bound) const { return "no state within " + std::to_string(bound) + " s"; }
  void after_pump() { ++after; }
};

TEST(Follow, PumpsUntilDoneCheckingBeforeEveryPump) {
  FollowHost host;
  CountingTurn turn{host, 5};
  follow(host, FollowBounds{10.0, 10.0, 0.25}, turn);
  EXPECT_EQ(host.pumps, 5);
  EXPECT_EQ(turn.checks, 5);
  EXPECT_EQ(turn.after, 5);
  EXPECT_LE(host.longest, 0.25);  // never longer than the poll period
}

TEST(Follow, ASignalEndsItWithTheNodesName) {
  FollowHost host;
  host.shutdown_after = 2;
  CountingTurn turn{host, 100};
  try {
    follow(host, FollowBounds{10.0, 10.0, 0.25}, turn);
    FAIL() << "a signal must end the loop";
  } catch (const Interrupted& e) {
    EXPECT_STREQ(e.what(), "agent 1: interrupted");
  }
  EXPECT_EQ(host.pumps, 2);
}

TEST(Follow, NoProgressWithinTheBoundIsAStallThatSaysWhy) {
  FollowHost host;
  host.advances = false;
  CountingTurn turn{host, 1};
  try {
    follow(host, FollowBounds{0.0, 10.0, 0.25}, turn);
    FAIL() << "no progress must expire the watchdog";
  } catch (const WatchdogExpired& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 25), "agent 1: no state within ");
  }
  EXPECT_EQ(host.pumps, 0);
}

TEST(ProgressWatchdog, RestartsWithTheLaterBoundOnProgressOrWhileHeld) {
  ProgressWatchdog watchdog(FollowBounds{0.0, 3600.0, 0.25}, 7);
  EXPECT_TRUE(watchdog.expired());  // the first bound: nothing came
  watchdog.observe(7, false);
  EXPECT_TRUE(watchdog.expired());  // the same progress restarts nothing
  watchdog.observe(8, false);
  EXPECT_FALSE(watchdog.expired());
  EXPECT_EQ(watchdog.bound(), 3600.0);
  ProgressWatchdog held(FollowBounds{0.0, 3600.0, 0.25}, 7);
  held.observe(7, true);  // paused: waiting is not a stall
  EXPECT_FALSE(held.expired());
}

}  // namespace
}  // namespace barsim::dds
