#include "runtime/peers.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace barsim::dds {
namespace {

barsim_msg_Status status(int role, int id, int phase, const char* origin, const char* message = "") {
  barsim_msg_Status s{};
  s.role = role;
  s.id = id;
  s.incarnation = static_cast<std::uint32_t>(std::hash<std::string>{}(origin));  // one per process
  s.phase = phase;
  s.origin = const_cast<char*>(origin);
  s.message = const_cast<char*>(message);
  return s;
}

dds_sample_info_t sample() {
  dds_sample_info_t info{};
  info.valid_data = true;
  info.instance_state = DDS_IST_ALIVE;
  return info;
}

/// The instance of the process that wrote s went not-alive (it died or left).
dds_sample_info_t gone() {
  dds_sample_info_t info{};
  info.valid_data = false;
  info.instance_state = DDS_IST_NOT_ALIVE_NO_WRITERS;
  return info;
}

TEST(Peers, TracksPhasesPerRoleAndId) {
  PeerTable t;
  t.update(status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_READY, "1@a"), sample());
  EXPECT_TRUE(t.in_phase(barsim_msg_ROLE_AGENT, 1, {barsim_msg_PHASE_READY}));
  EXPECT_FALSE(t.in_phase(barsim_msg_ROLE_AGENT, 2, {barsim_msg_PHASE_READY}));
  t.update(status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_RUNNING, "1@a"), sample());
  EXPECT_TRUE(t.in_phase(barsim_msg_ROLE_AGENT, 1, {barsim_msg_PHASE_READY, barsim_msg_PHASE_RUNNING}));
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 1)->origin, "1@a");
}

TEST(Peers, ASecondLiveProcessForOneRoleIsIgnoredAndItsExitChangesNothing) {
  PeerTable t;
  t.update(status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_RUNNING, "100@host"), sample());
  const barsim_msg_Status second = status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_READY, "200@host");
  t.update(second, sample());
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 2)->origin, "100@host");
  t.update(second, gone());
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 2)->phase, barsim_msg_PHASE_RUNNING);
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_AGENT}));
}

TEST(Peers, AProcessThatDiesBeforeFinishingIsLostAndMayBeReplaced) {
  PeerTable t;
  const barsim_msg_Status first = status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_RUNNING, "100@host");
  t.update(first, sample());
  t.update(first, gone());
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 1)->phase, kPhaseLost);
  EXPECT_EQ(*t.lost({barsim_msg_ROLE_AGENT}), "the agent 1 (100@host) is gone: its liveliness lapsed");
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_PLANT}));
  t.update(status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_READY, "300@host"), sample());
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 1)->origin, "300@host");
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_AGENT}));
}

TEST(Peers, AFinishedProcessIsNotLostWhenItLeavesAndMayBeFollowedByAnother) {
  PeerTable t;
  const barsim_msg_Status done = status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_DONE, "100@host");
  t.update(done, sample());
  EXPECT_FALSE(t.gone(barsim_msg_ROLE_AGENT, 2));
  t.update(done, gone());
  EXPECT_TRUE(t.finished(barsim_msg_ROLE_AGENT, 2));
  EXPECT_TRUE(t.gone(barsim_msg_ROLE_AGENT, 2));
  t.update(status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_READY, "200@host"), sample());
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 2)->origin, "200@host");
  EXPECT_FALSE(t.gone(barsim_msg_ROLE_AGENT, 2));
}

TEST(Peers, AStatusReadAfterItsProcessLeftTellsBothTheStatusAndTheLeaving) {
  PeerTable t;
  dds_sample_info_t left = sample();
  left.instance_state = DDS_IST_NOT_ALIVE_DISPOSED;
  t.update(status(barsim_msg_ROLE_SUPERVISOR, 0, barsim_msg_PHASE_DONE, "100@host"), left);
  EXPECT_TRUE(t.finished(barsim_msg_ROLE_SUPERVISOR, 0));
  EXPECT_TRUE(t.gone(barsim_msg_ROLE_SUPERVISOR, 0));
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_SUPERVISOR}));
  t.update(status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_RUNNING, "200@host"), left);
  EXPECT_EQ(*t.lost({barsim_msg_ROLE_AGENT}), "the agent 1 (200@host) is gone: its liveliness lapsed");
}

TEST(Peers, NamesTheProcessASignalStoppedWhicheverStatusArrivedFirst) {
  PeerTable t;
  t.update(status(barsim_msg_ROLE_SUPERVISOR, 0, barsim_msg_PHASE_INTERRUPTED, "100@host",
                  "supervisor: stopping because the agent 1 was interrupted"),
           sample());
  EXPECT_EQ(*t.interruption(), "the supervisor was interrupted");
  t.update(
      status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_INTERRUPTED, "200@host", "agent 1: interrupted by a signal"),
      sample());
  EXPECT_EQ(*t.interruption(), "the agent 1 was interrupted");
}

TEST(Peers, AnotherProcessLeavingDoesNotMakeTheFollowedOneGone) {
  PeerTable t;
  const barsim_msg_Status followed = status(barsim_msg_ROLE_SUPERVISOR, 0, barsim_msg_PHASE_RUNNING, "100@host");
  const barsim_msg_Status stray = status(barsim_msg_ROLE_SUPERVISOR, 0, barsim_msg_PHASE_DONE, "200@host");
  t.update(followed, sample());
  t.update(stray, sample());
  t.update(stray, gone());
  EXPECT_FALSE(t.gone(barsim_msg_ROLE_SUPERVISOR, 0));
  EXPECT_FALSE(t.finished(barsim_msg_ROLE_SUPERVISOR, 0));
  t.update(followed, gone());
  EXPECT_TRUE(t.gone(barsim_msg_ROLE_SUPERVISOR, 0));
  EXPECT_TRUE(t.lost({barsim_msg_ROLE_SUPERVISOR}));
}

TEST(Peers, ReportsTheFirstFailure) {
  PeerTable t;
  EXPECT_FALSE(t.failure());
  t.update(status(barsim_msg_ROLE_PLANT, 0, barsim_msg_PHASE_FAILED, "1@a", "no command for step 3"), sample());
  EXPECT_EQ(*t.failure(), "plant failed: no command for step 3");
  EXPECT_EQ(role_name(barsim_msg_ROLE_AGENT, 2), "agent 2");
}

TEST(Peers, ALossStandsOnlyWhenTheRuleSaysSo) {
  // A process that was itself frozen sees live peers lapse: the rule holds
  // such a loss back, and the peer may come back before it stands.
  PeerClock::time_point now{};
  PeerClock::time_point held_until{};
  PeerTable t(
      [&](PeerClock::time_point lost_at) {
        return LossReview{std::max(lost_at, held_until), " after this process was frozen"};
      },
      [&] { return now; });
  const barsim_msg_Status plant = status(barsim_msg_ROLE_PLANT, 0, barsim_msg_PHASE_RUNNING, "1@a");
  t.update(plant, sample());
  now += std::chrono::seconds(10);
  held_until = now + std::chrono::seconds(2);
  t.update(plant, gone());
  EXPECT_TRUE(t.lapsed(barsim_msg_ROLE_PLANT, 0));
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_PLANT})) << "not yet: it may come back";
  now += std::chrono::seconds(1);
  t.update(plant, sample());  // it was alive: discovered again
  EXPECT_FALSE(t.lapsed(barsim_msg_ROLE_PLANT, 0));
  EXPECT_TRUE(t.in_phase(barsim_msg_ROLE_PLANT, 0, {barsim_msg_PHASE_RUNNING}));
  now += std::chrono::seconds(5);
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_PLANT}));
  // Lapsed again, and this time it does not come back: the loss stands at the rule's time.
  held_until = now + std::chrono::seconds(2);
  t.update(plant, gone());
  now += std::chrono::seconds(1);
  EXPECT_FALSE(t.lost({barsim_msg_ROLE_PLANT}));
  now += std::chrono::seconds(1);
  EXPECT_EQ(t.lost({barsim_msg_ROLE_PLANT}).value_or(""),
            "the plant (1@a) is gone: its liveliness lapsed after this process was frozen");
}

}  // namespace
}  // namespace barsim::dds
