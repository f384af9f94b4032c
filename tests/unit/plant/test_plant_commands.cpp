// The plant's admission of commands and the lockstep step, on a fake transport.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/unit/plant/plant_harness.hpp"

namespace barsim::plant::test {
namespace {

using ::testing::ElementsAre;

TEST(PlantStage, NamesEveryStage) {
  EXPECT_STREQ(stage_name(PlantStage::kStartingUp), "starting up");
  EXPECT_STREQ(stage_name(PlantStage::kStepping), "stepping");
  EXPECT_STREQ(stage_name(PlantStage::kFaulted), "faulted");
  EXPECT_STREQ(stage_name(PlantStage::kFinished), "finished");
  EXPECT_STREQ(stage_name(PlantStage::kHandedOver), "handed over");
  EXPECT_STREQ(stage_name(PlantStage::kClosedEarly), "closed early");
}

TEST(PlantLogic, StartsOnceBothVehiclesAndTheRunInfoAreThere) {
  PlantHarness h(plant_scenario(10));
  EXPECT_EQ(h.logic.waiting_to_start(false), "vehicle 1, vehicle 2, the supervisor's run info");
  h.agent(2, dds::Phase::kReady);
  EXPECT_EQ(h.logic.waiting_to_start(true), "vehicle 1");
  h.agent(1, dds::Phase::kReady);
  EXPECT_EQ(h.logic.waiting_to_start(true), "");
  ASSERT_EQ(h.transport.assignments.size(), 2u);
  EXPECT_EQ(h.transport.assignments[0].vehicle_id, 2);
  EXPECT_EQ(h.transport.assignments[1].incarnation, PlantHarness::incarnation(1));
  EXPECT_EQ(h.transport.assignments[1].origin, "101@host");
  EXPECT_EQ(h.logic.stage(), PlantStage::kStartingUp);
  EXPECT_TRUE(h.transport.states.empty());
}

TEST(PlantLogic, LockstepPublishesStateKPlusOneOnceBothAnswerAndTheGrantCoversIt) {
  PlantHarness h(plant_scenario(10));
  h.start(false, 2);
  EXPECT_EQ(h.logic.stage(), PlantStage::kStepping);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0));
  h.command(1, 0);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0)) << "vehicle 2 has not answered";
  h.command(2, 0);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1));
  h.answer(1);
  h.answer(2);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 2)) << "the grant covers state 2, not 3";
  EXPECT_EQ(h.logic.stall_reason(2, 10.0), "no time grant covering step 3 within 10 s (granted up to step 2)");
  ASSERT_EQ(h.transport.progress.size(), 2u);
  EXPECT_EQ(h.transport.progress[1].step, 2) << "held up by the grant: it says where it is";
  h.grant(10);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 2, 3));
  const dds::PlantSample& s = h.transport.states.back();
  EXPECT_DOUBLE_EQ(s.t, 0.03);
  EXPECT_EQ(s.held[0].step, 2) << "state 3 carries the commands held over step 2";
  EXPECT_EQ(s.flags, 0u);
  EXPECT_TRUE(h.transport.reports.empty());
}

TEST(PlantLogic, LateCommandForAnOldStepIsRejectedAndTheStepWaits) {
  PlantHarness h(plant_scenario(10));
  h.start();
  h.answer(0);
  h.command(1, 0);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1));
  ASSERT_EQ(h.transport.reports.size(), 1u);
  const auto& r = h.transport.reports[0];
  EXPECT_EQ(r.kind, dds::ReportKind::kCommand);
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(r.step, 1);
  EXPECT_EQ(r.reason, "wrong step: vehicle 1's command for step 0 while the plant is at step 1");
  EXPECT_THAT(h.transport.logs, ElementsAre("rejected a command (1 so far): wrong step: vehicle 1's command for step 0 "
                                            "while the plant is at step 1"));
  h.answer(1);
  EXPECT_EQ(h.transport.states.back().rejected_commands, 1u) << "the state counts the rejections";
}

TEST(PlantLogic, LockstepDuplicateForTheCurrentStepStepsOnceThenIsLate) {
  PlantHarness h(plant_scenario(10));
  h.start();
  h.command(1, 0);
  h.command(1, 0);
  h.command(2, 0);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1));
  EXPECT_TRUE(h.transport.reports.empty()) << "the same answer again replaces the first";
  h.command(2, 0);
  ASSERT_EQ(h.transport.reports.size(), 1u);
  EXPECT_EQ(h.transport.reports[0].reason, "wrong step: vehicle 2's command for step 0 while the plant is at step 1");
}

TEST(PlantLogic, RealtimeRejectsADuplicateAndACommandForAStateNotPublished) {
  PlantHarness h(plant_scenario(10), realtime_config(PlantOptions::LossPolicy::kHold));
  h.start();
  h.command(1, 0);
  h.command(1, 0);
  h.command(1, 1);
  ASSERT_EQ(h.transport.reports.size(), 2u);
  EXPECT_EQ(h.transport.reports[0].reason, "wrong step: vehicle 1's command for step 0 while the plant is at step 0");
  EXPECT_EQ(h.transport.reports[1].reason, "wrong step: vehicle 1's command for step 1 while the plant is at step 0");
  EXPECT_THAT(h.transport.steps(), ElementsAre(0)) << "realtime steps at its deadlines, not on commands";
}

TEST(PlantLogic, CommandFromAStaleIncarnationOrAnUnassignedAgentIsRejected) {
  PlantHarness h(plant_scenario(10));
  h.agent(2, dds::Phase::kRunning);
  h.command(1, 0);
  h.command(2, 0, 99);
  ASSERT_EQ(h.transport.reports.size(), 2u);
  EXPECT_EQ(h.transport.reports[0].reason,
            "not from the assigned agent: vehicle 1's command from incarnation 11 (vehicle unassigned)");
  EXPECT_EQ(h.transport.reports[1].reason,
            "not from the assigned agent: vehicle 2's command from incarnation 99 (vehicle assigned to another agent)");
}

TEST(PlantLogic, CommandOnTheWrongVehiclesTopicIsRejected) {
  PlantHarness h(plant_scenario(10));
  h.start();
  h.command(1, 0, 0, 2);
  h.command(2, 0);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0)) << "vehicle 1 has not answered on its own topic";
  ASSERT_EQ(h.transport.reports.size(), 1u);
  EXPECT_EQ(h.transport.reports[0].reason,
            "on another vehicle's topic: vehicle 1's command on barsim/command/2 (expected vehicle 2's)");
}

TEST(PlantLogic, PrintsTheFirstTenRejectionsOfAKindThenEveryHundredth) {
  PlantHarness h(plant_scenario(10));
  h.start();
  for (int i = 0; i < 100; ++i) h.command(1, 5);
  EXPECT_EQ(h.transport.reports.size(), 100u) << "every rejection is reported";
  ASSERT_EQ(h.transport.logs.size(), 11u);
  EXPECT_EQ(h.transport.logs.back(),
            "rejected a command (100 so far): wrong step: vehicle 1's command for step 5 while the plant is at step 0");
}

}  // namespace
}  // namespace barsim::plant::test
