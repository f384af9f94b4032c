// Who holds a run id, and whether a newcomer may take its place in a run
// (runtime/run_lobby): a second supervisor of a run id, a second plant or
// recorder, an agent for a vehicle flown by a live one, a process whose
// scenario is not the run's.
#include "runtime/protocol/run_lobby.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <chrono>
#include <thread>

namespace barsim::dds {
namespace {

using ::testing::HasSubstr;
using Outcome = Claim::Outcome;

RunAnnouncement announcement(const char* run_id, std::uint32_t incarnation, std::int64_t announced_ns,
                             const char* supervisor) {
  RunAnnouncement a;
  a.run_id = run_id;
  a.incarnation = incarnation;
  a.announced_ns = announced_ns;
  a.scenario_digest = "00000000000000aa";
  a.supervisor = supervisor;
  a.scenario = "faults";
  return a;
}

SampleInfo sample() { return SampleInfo{true, true, 0}; }
SampleInfo gone() { return SampleInfo{false, false, 0}; }

TEST(RunLobby, TheFirstToAnnounceARunIdHoldsIt) {
  RunLobby lobby;
  lobby.update(announcement("x", 7, 2000, "2@h"), sample());
  lobby.update(announcement("x", 9, 1000, "1@h"), sample());
  lobby.update(announcement("y", 5, 3000, "3@h"), sample());
  EXPECT_EQ(lobby.announcements(), 3u);
  EXPECT_EQ(lobby.holder("x")->supervisor, "1@h");
  ASSERT_EQ(lobby.holders().size(), 2u);  // one per run id
  EXPECT_EQ(lobby.holders()[0].incarnation, 9u);
  EXPECT_EQ(lobby.holders()[1].run_id, "y");
  EXPECT_FALSE(lobby.holder("z"));
}

TEST(RunLobby, AtTheSameInstantTheLowerIncarnationHoldsIt) {
  RunLobby lobby;
  lobby.update(announcement("x", 9, 1000, "2@h"), sample());
  lobby.update(announcement("x", 4, 1000, "1@h"), sample());
  EXPECT_EQ(lobby.holder("x")->incarnation, 4u);
}

TEST(RunLobby, ASupervisorThatLeftHoldsNothing) {
  RunLobby lobby;
  const RunAnnouncement first = announcement("x", 9, 1000, "1@h");
  lobby.update(first, sample());
  lobby.update(announcement("x", 7, 2000, "2@h"), sample());
  RunAnnouncement change;  // an instance change: only the key fields
  change.run_id = "x";
  change.incarnation = 9;
  lobby.update(change, gone());
  EXPECT_EQ(lobby.holder("x")->supervisor, "2@h");
  EXPECT_EQ(lobby.announcements(), 1u);
}

void sleep_s(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

TEST(DiscoveryWait, BelievesWhatItFoundOnceNothingNewCameForAWhile) {
  DiscoveryWait discovery(0.05, 10.0);
  EXPECT_FALSE(discovery.settled(2, 2));
  sleep_s(0.03);
  EXPECT_FALSE(discovery.settled(3, 2)) << "a writer discovered: the quiet starts again";
  sleep_s(0.03);
  EXPECT_FALSE(discovery.settled(3, 3));
  sleep_s(0.06);
  EXPECT_TRUE(discovery.settled(3, 3));
}

TEST(DiscoveryWait, AWriterThatStaysSilentIsNotWaitedForLong) {
  DiscoveryWait discovery(0.02, 0.1);
  EXPECT_FALSE(discovery.settled(2, 1));
  sleep_s(0.05);
  EXPECT_FALSE(discovery.settled(2, 1)) << "quiet, but one writer unheard: its sample may be on its way";
  sleep_s(0.07);
  EXPECT_TRUE(discovery.settled(2, 1)) << "silent for the grace: it holds no place";
}

StatusMessage status(Role role, int id, std::uint32_t incarnation, Phase phase, const char* origin) {
  return StatusMessage{role, id, incarnation, phase, 812, origin, ""};
}

TEST(Claim, ASecondSupervisorOfARunIdIsTakenNamingTheHolder) {
  const PeerTable peers;
  const Claim c =
      claim(Newcomer{Role::kSupervisor, 0, 5, "00000000000000aa"}, announcement("x", 9, 1000, "1@h"), peers);
  EXPECT_EQ(c.outcome, Outcome::kTaken);
  EXPECT_EQ(c.why, "its supervisor is 1@h (scenario \"faults\")");
  EXPECT_EQ(claim(Newcomer{Role::kSupervisor, 0, 9, ""}, announcement("x", 9, 1000, "1@h"), peers).outcome,
            Outcome::kFree)
      << "its own announcement";
  EXPECT_EQ(claim(Newcomer{Role::kSupervisor, 0, 5, ""}, std::nullopt, peers).outcome, Outcome::kFree);
}

TEST(Claim, ASupervisorRefusesARunWhosePlantOrRecorderIsPastItsStartBeforeItHearsTheRunsSupervisor) {
  // Discovery has no order: a newcomer once heard the run's plant running
  // before the announcement and the status of the supervisor it follows.
  // A plant or recorder is ready only once it heard a supervisor announce
  // the run, and this one has not announced it yet.
  for (const Role role : {Role::kPlant, Role::kRecorder}) {
    PeerTable peers;
    peers.update(status(role, 0, 3, Phase::kStarting, "3@h"), sample());
    EXPECT_EQ(claim(Newcomer{Role::kSupervisor, 0, 5, ""}, std::nullopt, peers).outcome, Outcome::kFree)
        << "it waits for a supervisor: this one, perhaps";
    for (const Phase phase : {Phase::kReady, Phase::kRunning, Phase::kPaused}) {
      peers.update(status(role, 0, 3, phase, "3@h"), sample());
      const Claim c = claim(Newcomer{Role::kSupervisor, 0, 5, ""}, std::nullopt, peers);
      EXPECT_EQ(c.outcome, Outcome::kTaken) << phase_name(phase);
      EXPECT_EQ(c.why, fmt::format("its {} is 3@h ({} at step 812), which heard another supervisor's announcement",
                                   role_name(role, 0), phase_name(phase)));
      EXPECT_EQ(c.advice, "a run has one supervisor: give this process another --run-id, or none for a new run");
    }
  }
  PeerTable done;
  done.update(status(Role::kPlant, 0, 3, Phase::kDone, "3@h"), sample());
  EXPECT_EQ(claim(Newcomer{Role::kSupervisor, 0, 5, ""}, std::nullopt, done).outcome, Outcome::kEnded);
  PeerTable died;
  died.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), sample());
  died.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), gone());
  EXPECT_EQ(claim(Newcomer{Role::kSupervisor, 0, 5, ""}, std::nullopt, died).outcome, Outcome::kFree)
      << "a run whose plant died is over: its id may be used again";
}

TEST(PlaceWatch, AProcessThatHasNotStartedLeavesWhenAnotherOfItsPlaceIsUnderWay) {
  // Its claim found the place free before discovery found the process
  // holding it; this one has not stepped yet, the other has.
  PlaceWatch watch(Role::kPlant, 0, 5);
  watch.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), sample());
  EXPECT_FALSE(watch.lost_to()) << "its claim decides until it says something in the run";
  watch.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), gone());
  watch.published(Phase::kReady);
  EXPECT_FALSE(watch.lost_to());
  watch.update(status(Role::kRecorder, 0, 3, Phase::kRunning, "4@h"), sample());
  watch.update(status(Role::kPlant, 0, 5, Phase::kRunning, "own@h"), sample());
  EXPECT_FALSE(watch.lost_to()) << "another role, or this process itself";
  watch.update(status(Role::kPlant, 0, 3, Phase::kReady, "3@h"), sample());
  EXPECT_FALSE(watch.lost_to()) << "neither has started: the claim's order stands";
  watch.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), sample());
  ASSERT_TRUE(watch.lost_to());
  EXPECT_EQ(watch.lost_to()->outcome, Outcome::kTaken);
  EXPECT_EQ(watch.lost_to()->why, "its plant is 3@h (running at step 812)");
  EXPECT_EQ(watch.lost_to()->advice, "a run has one plant: give this process another --run-id");
  watch.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), gone());
  EXPECT_FALSE(watch.lost_to()) << "it left";
}

TEST(PlaceWatch, AProcessUnderWayStaysAndAgentsAreTheRostersBusiness) {
  PlaceWatch running(Role::kRecorder, 0, 5);
  running.published(Phase::kRunning);
  running.update(status(Role::kRecorder, 0, 3, Phase::kRunning, "3@h"), sample());
  EXPECT_FALSE(running.lost_to()) << "the newcomer is the other one";
  PlaceWatch agent(Role::kAgent, 2, 5);
  agent.published(Phase::kReady);
  agent.update(status(Role::kAgent, 2, 3, Phase::kRunning, "3@h"), sample());
  EXPECT_FALSE(agent.lost_to()) << "a vehicle's candidates wait for the plant to assign it";
}

TEST(Claim, ARunOfAnotherScenarioIsRefusedByEveryOtherRole) {
  const PeerTable peers;
  for (Role role : {Role::kPlant, Role::kAgent, Role::kRecorder}) {
    const Claim c = claim(Newcomer{role, 1, 5, "00000000000000bb"}, announcement("x", 9, 1000, "1@h"), peers);
    EXPECT_EQ(c.outcome, Outcome::kMismatch);
    EXPECT_EQ(c.why,
              "the supervisor of run x (1@h) runs scenario digest = 00000000000000aa, but this process has scenario "
              "digest = 00000000000000bb");
  }
}

TEST(Claim, ALivePlantOrRecorderHoldsItsPlace) {
  PeerTable peers;
  peers.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), sample());
  const Claim plant = claim(Newcomer{Role::kPlant, 0, 5, "00000000000000aa"}, announcement("x", 9, 1, "1@h"), peers);
  EXPECT_EQ(plant.outcome, Outcome::kTaken);
  EXPECT_EQ(plant.why, "its plant is 3@h (running at step 812)");
  EXPECT_EQ(claim(Newcomer{Role::kRecorder, 0, 5, "00000000000000aa"}, std::nullopt, peers).outcome, Outcome::kFree);
  peers.update(status(Role::kPlant, 0, 3, Phase::kRunning, "3@h"), gone());  // it died: its loss stands at once here
  EXPECT_EQ(claim(Newcomer{Role::kPlant, 0, 5, "00000000000000aa"}, std::nullopt, peers).outcome, Outcome::kFree);
}

TEST(Claim, AnAgentWaitsForTheAgentFlyingItsVehicleWhichMayBeDead) {
  PeerTable peers;
  peers.update(status(Role::kAgent, 2, 3, Phase::kRunning, "3@h"), sample());
  const Claim c = claim(Newcomer{Role::kAgent, 2, 5, ""}, std::nullopt, peers);
  EXPECT_EQ(c.outcome, Outcome::kWait);
  EXPECT_THAT(c.why, HasSubstr("its vehicle 2 is flown by agent 3@h"));
  EXPECT_EQ(claim(Newcomer{Role::kAgent, 1, 5, ""}, std::nullopt, peers).outcome, Outcome::kFree);
  peers.update(status(Role::kAgent, 2, 3, Phase::kRunning, "3@h"), gone());
  EXPECT_EQ(claim(Newcomer{Role::kAgent, 2, 5, ""}, std::nullopt, peers).outcome, Outcome::kFree);
}

TEST(Claim, ARunWhosePlantSaidItsLastWordHasEnded) {
  PeerTable peers;
  peers.update(status(Role::kPlant, 0, 3, Phase::kFailed, "3@h"), sample());
  const Claim c = claim(Newcomer{Role::kAgent, 2, 5, "00000000000000aa"}, announcement("x", 9, 1, "1@h"), peers);
  EXPECT_EQ(c.outcome, Outcome::kEnded);
  EXPECT_EQ(c.why, "its plant failed at step 812");
}

}  // namespace
}  // namespace barsim::dds
