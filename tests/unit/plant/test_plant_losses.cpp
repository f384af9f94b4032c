// Lost, rejoining and refused agents and a lost supervisor, on a fake transport.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "runtime/protocol/watchdog.hpp"
#include "tests/unit/plant/plant_harness.hpp"

namespace barsim::plant::test {
namespace {

using ::testing::ElementsAre;

/// A lockstep run at state 1, vehicle 1's agent lost 0.25 s after its answer to state 0.
struct LostVehicle : ::testing::Test {
  LostVehicle() {
    h.start();
    h.answer(0);
    h.transport.wait(0.25);
    h.lose_agent(1);
  }
  PlantHarness h{plant_scenario(10)};
};

TEST_F(LostVehicle, PausesTheLockstepRunUntilAnAgentRejoins) {
  ASSERT_EQ(h.transport.incidents.size(), 1u);
  const dds::Incident& lost = h.transport.incidents[0];
  EXPECT_EQ(lost.kind, dds::IncidentKind::kLost);
  EXPECT_EQ(lost.vehicle_id, 1);
  EXPECT_EQ(lost.step, 1);
  EXPECT_DOUBLE_EQ(lost.latency, 0.25);
  EXPECT_EQ(lost.message,
            "vehicle 1 lost at step 1: agent 101@host's liveliness lapsed, detected 0.250 s after its last command; "
            "paused at step 1, waiting up to 60 s for an agent to rejoin");
  EXPECT_EQ(h.transport.assignments.back().incarnation, 0u) << "the vehicle has no agent";
  h.logic.lockstep_turn();
  ASSERT_EQ(h.transport.statuses.size(), 1u);
  EXPECT_EQ(h.transport.statuses[0].phase, dds::Phase::kPaused);
  EXPECT_EQ(h.transport.statuses[0].message, "paused at step 1: waiting for vehicle 1 (no agent)");
  EXPECT_TRUE(h.logic.paused());
  h.command(2, 1);
  h.command(1, 1);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1)) << "the lost agent's command is not its vehicle's any more";
  EXPECT_EQ(h.transport.reports.back().reason,
            "not from the assigned agent: vehicle 1's command from incarnation 11 (vehicle unassigned)");
}

TEST_F(LostVehicle, FailsTheRunWhenNoAgentRejoinsWithinTheRejoinTimeout) {
  h.logic.lockstep_turn();
  h.transport.wait(59.0);
  EXPECT_NO_THROW(h.logic.lockstep_turn());
  h.transport.wait(2.0);
  EXPECT_EQ(thrown_by<dds::WatchdogExpired>([&] { h.logic.lockstep_turn(); }),
            "plant: vehicle 1 was lost at step 1 and no agent rejoined within 60 s (--rejoin-timeout)");
}

TEST_F(LostVehicle, ARejoiningAgentGetsTheStateAgainAndTheRunResumesOnceItAnswersALaterOne) {
  h.status(dds::Role::kAgent, 1, 21, dds::Phase::kRunning, "201@host");
  const dds::Assignment& given = h.transport.assignments.back();
  EXPECT_EQ(given.incarnation, 21u);
  EXPECT_EQ(given.origin, "201@host");
  EXPECT_GT(given.epoch, h.transport.assignments[0].epoch) << "a new epoch: resume from the onboard state";
  EXPECT_EQ(h.transport.incidents.back().message, "vehicle 1 rejoined at step 1: agent 201@host took it over");
  EXPECT_EQ(h.transport.incidents.back().kind, dds::IncidentKind::kRejoined);
  h.logic.lockstep_turn();
  EXPECT_EQ(h.transport.statuses.back().message, "paused at step 1: waiting for vehicle 1 (agent rejoining)");
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 1)) << "state 1 again, for the agent that missed it";
  h.transport.agents_match = false;
  h.logic.lockstep_turn();
  EXPECT_EQ(h.transport.states.size(), 3u) << "not re-sent before the streams match again";
  h.command(1, 1, 21);
  h.command(2, 1);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 1, 2));
  h.command(1, 2, 21);
  h.command(2, 2);
  h.logic.lockstep_turn();
  EXPECT_EQ(h.transport.statuses.back().phase, dds::Phase::kRunning);
  EXPECT_EQ(h.transport.statuses.back().message, "resumed at step 3");
  EXPECT_FALSE(h.logic.paused());
}

TEST_F(LostVehicle, ARejoiningAgentThatNeverAnswersFailsTheRunWithinTheRejoinTimeout) {
  h.status(dds::Role::kAgent, 1, 21, dds::Phase::kRunning, "201@host");
  h.logic.lockstep_turn();
  h.transport.wait(61.0);
  EXPECT_EQ(thrown_by<dds::WatchdogExpired>([&] { h.logic.lockstep_turn(); }),
            "plant: vehicle 1's agent 201@host took it over at step 1 but has not answered state 1 within 60 s "
            "(--rejoin-timeout)");
}

TEST(PlantLogic, RealtimeHoldsALostVehiclesLastCommand) {
  PlantHarness h(plant_scenario(10), realtime_config(PlantOptions::LossPolicy::kHold));
  h.start();
  h.answer(0);
  h.lose_agent(2);
  EXPECT_EQ(h.transport.incidents.back().message,
            "vehicle 2 lost at step 0: agent 102@host's liveliness lapsed, detected 0.000 s after its last command; "
            "holding its last command");
  h.logic.deadline_reached(0, 0.002);
  h.logic.step_realtime();
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1));
  EXPECT_EQ(h.transport.states.back().held[1].step, 0) << "its last command, held";
  EXPECT_DOUBLE_EQ(h.transport.states.back().lateness, 0.002);
  h.lose_agent(1);
  EXPECT_NO_THROW(h.logic.deadline_reached(5000, 0.0)) << "a lost vehicle's command may grow old";
}

TEST(PlantLogic, RealtimeAbortsOnALostVehicleWithOnVehicleLossAbort) {
  PlantHarness h(plant_scenario(10), realtime_config(PlantOptions::LossPolicy::kAbort));
  h.start();
  h.answer(0);
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.lose_agent(2); }),
            "plant: vehicle 2's agent 102@host was lost at step 0 (detected 0.000 s after its last command)");
  EXPECT_EQ(h.transport.incidents.back().message,
            "vehicle 2 lost at step 0: agent 102@host's liveliness lapsed, detected 0.000 s after its last command; "
            "aborting the run (--on-vehicle-loss abort)");
}

TEST(PlantLogic, RealtimeCountsDeadlineMissesAndFailsOnACommandOlderThanTheStepTimeout) {
  PlantHarness h(plant_scenario(10), realtime_config(PlantOptions::LossPolicy::kHold));
  h.start();
  h.answer(0);
  h.logic.deadline_reached(0, 0.0);
  h.logic.step_realtime();
  h.logic.deadline_reached(1, 0.0);  // both commands are for step 0: two misses
  EXPECT_THAT(h.logic.done_report(1.0), ::testing::HasSubstr("2 deadline misses"));
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.deadline_reached(1001, 0.0); }),
            "plant: vehicle 1's newest command is for step 0, 1001 steps (10.010 s) old at step 1001: more than "
            "the step timeout of 10 s");
}

TEST(PlantLogic, RefusesASecondAgentForAVehicleThatLeavesWithoutFlyingIt) {
  PlantHarness h(plant_scenario(10));
  h.start();
  h.status(dds::Role::kAgent, 1, 21, dds::Phase::kReady, "201@host");
  EXPECT_EQ(h.transport.assignments.size(), 2u) << "a candidate, not an assignment";
  h.status(dds::Role::kAgent, 1, 21, dds::Phase::kReady, "201@host", false);
  ASSERT_EQ(h.transport.incidents.size(), 1u);
  EXPECT_EQ(h.transport.incidents[0].kind, dds::IncidentKind::kRefused);
  EXPECT_EQ(h.transport.incidents[0].message, "refused agent 201@host for vehicle 1: it is flown by agent 101@host");
}

TEST(PlantLogic, StopsWhenTheSupervisorIsLostAtTheLastStepItGranted) {
  PlantHarness h(plant_scenario(10));
  h.start(false, 1);
  h.status(dds::Role::kSupervisor, 0, 30, dds::Phase::kRunning, "300@host");
  h.answer(0);
  h.answer(1);
  EXPECT_NO_THROW(h.logic.lockstep_turn());
  h.status(dds::Role::kSupervisor, 0, 30, dds::Phase::kRunning, "300@host", false);
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.lockstep_turn(); }),
            "plant: the supervisor (300@host) is gone: its liveliness lapsed: stopped at step 1, the last step it "
            "granted");
}

TEST(PlantLogic, FailsWhenAPeerFailed) {
  PlantHarness h(plant_scenario(10));
  h.start();
  h.status(dds::Role::kRecorder, 0, 40, dds::Phase::kFailed, "400@host", true, "disk full");
  const std::string failed = "plant: stopping because recorder failed: disk full";
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.lockstep_turn(); }), failed);
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.fail_if_the_run_cannot_go_on(0); }), failed);
}

}  // namespace
}  // namespace barsim::plant::test
