#include "runtime/protocol/peers.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace barsim::dds {
namespace {

StatusMessage status(Role role, int id, Phase phase, const char* origin, const char* message = "") {
  const auto incarnation = static_cast<std::uint32_t>(std::hash<std::string>{}(origin));  // one per process
  return StatusMessage{role, id, incarnation, phase, 0, origin, message};
}

SampleInfo sample() { return SampleInfo{true, true, 0}; }

/// The instance of the process that wrote s went not-alive (it died or left).
SampleInfo gone() { return SampleInfo{false, false, 0}; }

TEST(Peers, TracksPhasesPerRoleAndId) {
  PeerTable t;
  t.update(status(Role::kAgent, 1, Phase::kReady, "1@a"), sample());
  EXPECT_TRUE(t.in_phase(Role::kAgent, 1, {Phase::kReady}));
  EXPECT_FALSE(t.in_phase(Role::kAgent, 2, {Phase::kReady}));
  t.update(status(Role::kAgent, 1, Phase::kRunning, "1@a"), sample());
  EXPECT_TRUE(t.in_phase(Role::kAgent, 1, {Phase::kReady, Phase::kRunning}));
  EXPECT_EQ(t.find(Role::kAgent, 1)->origin, "1@a");
}

TEST(Peers, SomeoneIsPresentUntilEveryProcessFollowedHasGone) {
  PeerTable t;
  EXPECT_FALSE(t.anyone_present());
  const StatusMessage agent = status(Role::kAgent, 1, Phase::kRunning, "1@a");
  const StatusMessage recorder = status(Role::kRecorder, 0, Phase::kDone, "2@a");
  t.update(agent, sample());
  t.update(recorder, sample());
  EXPECT_TRUE(t.anyone_present());
  t.update(agent, gone());  // died
  EXPECT_TRUE(t.anyone_present()) << "the recorder finished but is still there";
  t.update(recorder, gone());  // left
  EXPECT_FALSE(t.anyone_present());
}

TEST(Peers, SomeoneElseIsPresentUntilEveryOtherProcessHasGone) {
  // The judge of a run stays until the others have left; its own status is in its table too.
  PeerTable t;
  const StatusMessage agent = status(Role::kAgent, 1, Phase::kDone, "1@a");
  const StatusMessage recorder = status(Role::kRecorder, 0, Phase::kDone, "2@a");
  t.update(agent, sample());
  t.update(recorder, sample());
  EXPECT_TRUE(t.anyone_present_but(Role::kRecorder, 0));
  EXPECT_TRUE(t.anyone_present_but(Role::kAgent, 2)) << "another agent's id is someone else";
  t.update(agent, gone());
  EXPECT_FALSE(t.anyone_present_but(Role::kRecorder, 0)) << "only the recorder itself is left";
  EXPECT_TRUE(t.anyone_present());
}

TEST(Peers, ASecondLiveProcessForOneRoleIsIgnoredAndItsExitChangesNothing) {
  PeerTable t;
  t.update(status(Role::kAgent, 2, Phase::kRunning, "100@host"), sample());
  const StatusMessage second = status(Role::kAgent, 2, Phase::kReady, "200@host");
  t.update(second, sample());
  EXPECT_EQ(t.find(Role::kAgent, 2)->origin, "100@host");
  t.update(second, gone());
  EXPECT_EQ(t.find(Role::kAgent, 2)->phase, Phase::kRunning);
  EXPECT_FALSE(t.lost({Role::kAgent}));
}

TEST(Peers, AProcessThatDiesBeforeFinishingIsLostAndMayBeReplaced) {
  PeerTable t;
  const StatusMessage first = status(Role::kAgent, 1, Phase::kRunning, "100@host");
  t.update(first, sample());
  t.update(first, gone());
  EXPECT_EQ(t.find(Role::kAgent, 1)->phase, Phase::kLost);
  EXPECT_EQ(*t.lost({Role::kAgent}), "the agent 1 (100@host) is gone: its liveliness lapsed");
  EXPECT_FALSE(t.lost({Role::kPlant}));
  t.update(status(Role::kAgent, 1, Phase::kReady, "300@host"), sample());
  EXPECT_EQ(t.find(Role::kAgent, 1)->origin, "300@host");
  EXPECT_FALSE(t.lost({Role::kAgent}));
}

TEST(Peers, AFinishedProcessIsNotLostWhenItLeavesAndMayBeFollowedByAnother) {
  PeerTable t;
  const StatusMessage done = status(Role::kAgent, 2, Phase::kDone, "100@host");
  t.update(done, sample());
  EXPECT_FALSE(t.gone(Role::kAgent, 2));
  t.update(done, gone());
  EXPECT_TRUE(t.finished(Role::kAgent, 2));
  EXPECT_TRUE(t.gone(Role::kAgent, 2));
  t.update(status(Role::kAgent, 2, Phase::kReady, "200@host"), sample());
  EXPECT_EQ(t.find(Role::kAgent, 2)->origin, "200@host");
  EXPECT_FALSE(t.gone(Role::kAgent, 2));
}

TEST(Peers, AStatusReadAfterItsProcessLeftTellsBothTheStatusAndTheLeaving) {
  PeerTable t;
  SampleInfo left = sample();
  left.alive = false;  // the data, and its instance already not alive
  t.update(status(Role::kSupervisor, 0, Phase::kDone, "100@host"), left);
  EXPECT_TRUE(t.finished(Role::kSupervisor, 0));
  EXPECT_TRUE(t.gone(Role::kSupervisor, 0));
  EXPECT_FALSE(t.lost({Role::kSupervisor}));
  t.update(status(Role::kAgent, 1, Phase::kRunning, "200@host"), left);
  EXPECT_EQ(*t.lost({Role::kAgent}), "the agent 1 (200@host) is gone: its liveliness lapsed");
}

TEST(Peers, NamesTheProcessASignalStoppedWhicheverStatusArrivedFirst) {
  PeerTable t;
  // The supervisor's status came first (seen in CI under load): it names the
  // process the signal reached, and so does this table.
  t.update(status(Role::kSupervisor, 0, Phase::kInterrupted, "100@host",
                  "supervisor: stopping because the agent 1 was interrupted"),
           sample());
  EXPECT_EQ(*t.interruption(), "the agent 1 was interrupted");
  t.update(status(Role::kAgent, 1, Phase::kInterrupted, "200@host", "agent 1: interrupted by a signal"), sample());
  EXPECT_EQ(*t.interruption(), "the agent 1 was interrupted");
}

TEST(Peers, AChainOfStopsNamesItsFirstLink) {
  PeerTable t;
  t.update(status(Role::kRecorder, 0, Phase::kInterrupted, "300@host",
                  "recorder: stopping because the plant was interrupted: plant: stopping because the agent 2 was "
                  "interrupted"),
           sample());
  EXPECT_EQ(*t.interruption(), "the agent 2 was interrupted");
}

TEST(Peers, AnotherProcessLeavingDoesNotMakeTheFollowedOneGone) {
  PeerTable t;
  const StatusMessage followed = status(Role::kSupervisor, 0, Phase::kRunning, "100@host");
  const StatusMessage stray = status(Role::kSupervisor, 0, Phase::kDone, "200@host");
  t.update(followed, sample());
  t.update(stray, sample());
  t.update(stray, gone());
  EXPECT_FALSE(t.gone(Role::kSupervisor, 0));
  EXPECT_FALSE(t.finished(Role::kSupervisor, 0));
  t.update(followed, gone());
  EXPECT_TRUE(t.gone(Role::kSupervisor, 0));
  EXPECT_TRUE(t.lost({Role::kSupervisor}));
}

TEST(Peers, ReportsTheFirstFailure) {
  PeerTable t;
  EXPECT_FALSE(t.failure());
  t.update(status(Role::kPlant, 0, Phase::kFailed, "1@a", "no command for step 3"), sample());
  EXPECT_EQ(*t.failure(), "plant failed: no command for step 3");
  EXPECT_EQ(role_name(Role::kAgent, 2), "agent 2");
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
  const StatusMessage plant = status(Role::kPlant, 0, Phase::kRunning, "1@a");
  t.update(plant, sample());
  now += std::chrono::seconds(10);
  held_until = now + std::chrono::seconds(2);
  t.update(plant, gone());
  EXPECT_TRUE(t.lapsed(Role::kPlant, 0));
  EXPECT_FALSE(t.lost({Role::kPlant})) << "not yet: it may come back";
  now += std::chrono::seconds(1);
  t.update(plant, sample());  // it was alive: discovered again
  EXPECT_FALSE(t.lapsed(Role::kPlant, 0));
  EXPECT_TRUE(t.in_phase(Role::kPlant, 0, {Phase::kRunning}));
  now += std::chrono::seconds(5);
  EXPECT_FALSE(t.lost({Role::kPlant}));
  // Lapsed again, and this time it does not come back: the loss stands at the rule's time.
  held_until = now + std::chrono::seconds(2);
  t.update(plant, gone());
  now += std::chrono::seconds(1);
  EXPECT_FALSE(t.lost({Role::kPlant}));
  now += std::chrono::seconds(1);
  EXPECT_EQ(t.lost({Role::kPlant}).value_or(""),
            "the plant (1@a) is gone: its liveliness lapsed after this process was frozen");
}

TEST(Peers, APeerThatLapsedHasLeftOnlyOnceItsLossStands) {
  // Seen: the recorder, frozen for about its lease at the end of a run,
  // resumed with every peer's lease lapsed in its own view, took the
  // supervisor for gone and left at once, before the plant had its last
  // confirmation: the run failed after --rejoin-timeout. A lapse is a
  // departure only once the rule lets the loss stand; a process that
  // finished and then left has left at once.
  PeerClock::time_point now{};
  PeerClock::time_point held_until{};
  PeerTable t(
      [&](PeerClock::time_point lost_at) {
        return LossReview{std::max(lost_at, held_until), ""};
      },
      [&] { return now; });
  const StatusMessage supervisor = status(Role::kSupervisor, 0, Phase::kRunning, "1@a");
  t.update(supervisor, sample());
  held_until = now + std::chrono::seconds(2);
  t.update(supervisor, gone());
  EXPECT_FALSE(t.gone(Role::kSupervisor, 0)) << "it may come back: this process was frozen";
  EXPECT_TRUE(t.anyone_present());
  now += std::chrono::seconds(1);
  t.update(supervisor, sample());  // discovered again
  EXPECT_FALSE(t.gone(Role::kSupervisor, 0));
  t.update(status(Role::kSupervisor, 0, Phase::kDone, "1@a"), sample());
  held_until = now + std::chrono::seconds(2);
  t.update(supervisor, gone());
  EXPECT_TRUE(t.gone(Role::kSupervisor, 0)) << "it finished, then left";
  EXPECT_FALSE(t.anyone_present());
  const StatusMessage agent = status(Role::kAgent, 1, Phase::kRunning, "2@a");
  t.update(agent, sample());
  held_until = now + std::chrono::seconds(2);
  t.update(agent, gone());
  now += std::chrono::milliseconds(1999);
  EXPECT_FALSE(t.gone(Role::kAgent, 1));
  now += std::chrono::milliseconds(1);
  EXPECT_TRUE(t.gone(Role::kAgent, 1)) << "it did not come back: its loss stands, and it has left";
  EXPECT_FALSE(t.anyone_present());
}

TEST(Peers, AFinishedPeerThatLapsedInThisProcessesFreezeHasLeftOnlyOnceItsLossStands) {
  // Seen in CI: the recorder, frozen for its lease at the end of a run,
  // resumed with every peer's lease lapsed in its own view. Agent 1 had said
  // DONE, so its lapse read as "finished, then left": the recorder said DONE,
  // saw nobody left to tell and exited before agent 1 had discovered it
  // again, and agent 1 exited 1 from a completed run. A finished peer whose
  // lapse this process's own freeze explains may be waiting for this
  // process's word: it has left only once its loss stands.
  PeerClock::time_point now{};
  PeerClock::time_point held_until{};
  bool after_a_freeze = true;
  PeerTable t(
      [&](PeerClock::time_point lost_at) {
        if (!after_a_freeze) return LossReview{lost_at, ""};
        return LossReview{std::max(lost_at, held_until), " after this process was frozen", true};
      },
      [&] { return now; });
  const StatusMessage agent = status(Role::kAgent, 1, Phase::kDone, "2@a");
  t.update(agent, sample());
  held_until = now + std::chrono::seconds(2);
  t.update(agent, gone());
  EXPECT_FALSE(t.gone(Role::kAgent, 1)) << "it may be alive and waiting: this process was frozen";
  EXPECT_TRUE(t.anyone_present());
  now += std::chrono::seconds(1);
  t.update(agent, sample());  // discovered again: it is there until it leaves
  EXPECT_TRUE(t.anyone_present());
  after_a_freeze = false;
  t.update(agent, gone());
  EXPECT_TRUE(t.gone(Role::kAgent, 1)) << "a lapse after this process's freeze was over: it finished, then left";
}

}  // namespace
}  // namespace barsim::dds
