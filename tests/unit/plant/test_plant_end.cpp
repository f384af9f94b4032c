// The end of a run (final state, epilogue, the agents' end, the recording
// closed), a run that ends early, a needed disturbance refused and a
// physical fault, on a fake transport.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "tests/unit/plant/plant_harness.hpp"

namespace barsim::plant::test {
namespace {

using ::testing::ElementsAre;

/// A pulse on the bar over step 1, force_z [N] upwards, then the TOML extra.
Scenario with_bar_pulse(int steps, double force_z, const std::string& extra = "") {
  return plant_scenario(steps, fmt::format(R"(
[[timeline.disturbance]]
time = 0.01
duration = 0.01
target = "bar"
force = [0.0, 0.0, {}]
)",
                                           force_z) +
                                   extra);
}

/// The supervisor's grant, counting the pulse, and the pulse itself.
void grant_and_send_the_pulse(PlantHarness& h) {
  h.grant(1000, 1);
  h.logic.on_disturbance(h.scenario.disturbances[0]);
}

TEST(PlantEnd, TheLastStateIsFinalAndItsAnswersMakeTheEpilogue) {
  PlantHarness h(plant_scenario(3));
  h.start();
  h.answer_up_to(2);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 2, 3));
  EXPECT_EQ(h.transport.states.back().flags, dds::kStateFinal);
  EXPECT_EQ(h.transport.progress.back().step, 3);
  EXPECT_EQ(h.logic.stage(), PlantStage::kStepping);
  const int wakes = h.transport.wakes;
  h.answer(3);
  EXPECT_EQ(h.logic.stage(), PlantStage::kFinished);
  EXPECT_GT(h.transport.wakes, wakes) << "the node's thread ends its follow loop";
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 2, 3, 3));
  const dds::PlantSample& epilogue = h.transport.states.back();
  EXPECT_EQ(epilogue.flags, dds::kStateEpilogue);
  EXPECT_EQ(epilogue.held[0].step, 3) << "the answers to the final state";
  EXPECT_EQ(epilogue.held[1].step, 3);
  EXPECT_TRUE(h.logic.recording_confirmed()) << "without a recorder nothing is kept";
  EXPECT_THAT(h.logic.done_report(0.5), ::testing::StartsWith("done at step 3 (t = 0.03 s) in 0.500 s wall: 6 steps/s; "
                                                              "0 commands and 0 disturbances rejected; 0 deadline "
                                                              "misses"));
  EXPECT_TRUE(h.logic.close_the_recording());
  EXPECT_EQ(h.logic.stage(), PlantStage::kHandedOver);
  EXPECT_FALSE(h.logic.close_the_recording()) << "once";
  EXPECT_EQ(h.transport.states.size(), 5u);
}

TEST(PlantEnd, WaitsForEveryAgentToReportTheEndOfItsPart) {
  PlantHarness h(plant_scenario(2));
  h.start();
  h.answer_up_to(2);
  ASSERT_EQ(h.logic.stage(), PlantStage::kFinished);
  EXPECT_FALSE(h.logic.agents_ended());
  EXPECT_EQ(h.logic.agent_not_ended(10.0), "vehicle 1's agent 101@host did not report the end of its part within 10 s");
  h.agent(1, dds::Phase::kDone);
  EXPECT_FALSE(h.logic.agents_ended());
  EXPECT_EQ(h.logic.agent_not_ended(10.0), "vehicle 2's agent 102@host did not report the end of its part within 10 s");
  h.agent(2, dds::Phase::kDone);
  EXPECT_TRUE(h.logic.agents_ended());
}

TEST(PlantEnd, NoVehicleChangesHandsAfterTheLastStep) {
  PlantHarness h(plant_scenario(2));
  h.start();
  h.answer_up_to(2);
  const std::size_t assignments = h.transport.assignments.size();
  h.lose_agent(1);
  EXPECT_EQ(h.transport.incidents.back().message,
            "vehicle 1 lost at step 2: agent 101@host's liveliness lapsed, detected 0.000 s after its last command; "
            "after the last step, before it reported the end of its part");
  h.status(dds::Role::kAgent, 1, 21, dds::Phase::kRunning, "201@host");
  EXPECT_EQ(h.transport.assignments.size(), assignments + 1) << "the loss only, no new agent";
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.agents_ended(); }),
            "plant: vehicle 1's agent 101@host was lost after the last step, before it reported the end of its "
            "part (every row is recorded)");
}

TEST(PlantEnd, RealtimeFinishesWithTheEpilogueAfterTheLastDeadline) {
  PlantHarness h(plant_scenario(2), realtime_config(PlantOptions::LossPolicy::kHold));
  h.start();
  h.answer(0);
  h.logic.step_realtime();
  h.logic.step_realtime();
  EXPECT_EQ(h.transport.states.back().flags, dds::kStateFinal);
  h.logic.finish_realtime();
  EXPECT_EQ(h.logic.stage(), PlantStage::kFinished);
  EXPECT_EQ(h.transport.states.back().flags, dds::kStateEpilogue);
  EXPECT_EQ(h.transport.states.back().held[0].step, 0) << "realtime holds the newest command";
}

TEST(PlantEnd, ARunEndingEarlyClosesTheRowOfItsLastStateOnlyWhenItsAnswersAreIn) {
  PlantHarness answered(plant_scenario(10));
  answered.start();
  answered.answer(0);
  answered.answer(1);
  EXPECT_TRUE(answered.logic.close_the_recording());
  EXPECT_EQ(answered.logic.stage(), PlantStage::kClosedEarly);
  EXPECT_THAT(answered.transport.steps(), ElementsAre(0, 1, 2));
  answered.answer(2);
  EXPECT_THAT(answered.transport.steps(), ElementsAre(0, 1, 2)) << "no step after the recording closed";

  PlantHarness waiting(plant_scenario(10));
  waiting.start();
  waiting.answer(0);
  waiting.command(1, 1);
  EXPECT_TRUE(waiting.logic.close_the_recording());
  EXPECT_THAT(waiting.transport.steps(), ElementsAre(0, 1)) << "state 1's answers are not in: no epilogue";

  PlantHarness starting(plant_scenario(10));
  EXPECT_TRUE(starting.logic.close_the_recording());
  EXPECT_EQ(starting.logic.stage(), PlantStage::kClosedEarly);
  EXPECT_TRUE(starting.transport.states.empty());
}

TEST(PlantEnd, AppliesAnAdmittedDisturbanceAtItsFirstStep) {
  PlantHarness h(with_bar_pulse(5, 1.0));
  h.start();
  grant_and_send_the_pulse(h);
  h.answer_up_to(2);
  ASSERT_EQ(h.transport.reports.size(), 1u);
  EXPECT_TRUE(h.transport.reports[0].applied);
  EXPECT_EQ(h.transport.reports[0].kind, dds::ReportKind::kDisturbance);
  EXPECT_EQ(h.transport.reports[0].sequence, 1u);
  EXPECT_EQ(h.transport.reports[0].step, 1);
}

TEST(PlantEnd, ARefusedDisturbanceThatTheRunNeedsStopsItAfterTheGrace) {
  PlantHarness h(with_bar_pulse(5, 1.0));
  h.start();
  DisturbanceEvent wrong = h.scenario.disturbances[0];
  wrong.force.z() = 2.0;
  h.logic.on_disturbance(wrong);
  ASSERT_EQ(h.transport.reports.size(), 1u);
  EXPECT_FALSE(h.transport.reports[0].applied);
  EXPECT_EQ(h.transport.reports[0].sequence, 1u);
  EXPECT_EQ(h.transport.reports[0].reason,
            "it differs from this process's scenario: force (0, 0, 2) instead of (0, 0, 1)");
  EXPECT_NO_THROW(h.logic.lockstep_turn()) << "the grant does not count it yet";
  h.grant(1000, 1);
  EXPECT_NO_THROW(h.logic.lockstep_turn()) << "the supervisor's own may still come";
  std::this_thread::sleep_for(dds::NeededRefusal::kGrace + std::chrono::milliseconds(50));
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.lockstep_turn(); }),
            "plant: disturbance 1 was refused: " + h.transport.reports[0].reason +
                "; the run cannot go on without it (step 0 waits for it): stopping the run");
}

TEST(PlantEnd, APhysicalFaultPublishesTheStateFlaggedAndStopsTheRun) {
  PlantHarness h(with_bar_pulse(10, 1e5, "[cables]\nmodel = \"rigid\"\n"));  // the run stops at slack
  h.start();
  grant_and_send_the_pulse(h);
  h.answer(0);
  const int wakes = h.transport.wakes;
  h.answer(1);
  EXPECT_EQ(h.logic.stage(), PlantStage::kFaulted);
  ASSERT_TRUE(h.logic.fault().has_value());
  EXPECT_GT(h.transport.wakes, wakes);
  EXPECT_THAT(h.transport.steps(), ElementsAre(0, 1, 2));
  EXPECT_EQ(h.transport.states.back().flags, dds::kStateFault);
  ASSERT_EQ(h.transport.incidents.size(), 1u);
  EXPECT_EQ(h.transport.incidents[0].kind, dds::IncidentKind::kFault);
  EXPECT_EQ(h.transport.incidents[0].step, 1);
  EXPECT_EQ(h.transport.incidents[0].message, h.logic.fault()->message);
  EXPECT_EQ(h.logic.fault()->message,
            "cable 1 went slack in the step to t = 0.020 s (tension -3.768e+04 N): the rigid-cable model no longer "
            "holds");
  h.answer(2);
  EXPECT_EQ(h.transport.states.size(), 3u) << "no step after a fault";
  EXPECT_TRUE(h.logic.close_the_recording());
  EXPECT_EQ(h.transport.states.size(), 3u) << "the fault closed the last row: no epilogue";
  EXPECT_EQ(h.logic.stage(), PlantStage::kClosedEarly);
}

TEST(PlantEnd, HybridCablesGoSlackWithoutAFaultAndTheStateSaysWhich) {
  PlantHarness h(with_bar_pulse(10, 60.0));  // hybrid cables, the default
  h.start();
  grant_and_send_the_pulse(h);
  h.answer_up_to(3);
  EXPECT_EQ(h.logic.stage(), PlantStage::kStepping);
  EXPECT_FALSE(h.logic.fault().has_value());
  EXPECT_TRUE(h.transport.incidents.empty());
  const dds::PlantSample& before = h.transport.states[1];
  const dds::PlantSample& after = h.transport.states[2];  // the pulse acted in step 1
  EXPECT_EQ(before.flags & dds::kStateSlack, 0u);
  EXPECT_EQ(after.flags & dds::kStateSlack, dds::kStateSlack);
  EXPECT_EQ(after.cables.taut, (CableModes{false, false}));
  ASSERT_EQ(after.cables.event_count, 2);
  EXPECT_EQ(after.cables.events[0].kind, CableEventKind::kSlack);
  EXPECT_EQ(after.cables.events[0].t, 0.01);  // at the pulse's first instant
}

}  // namespace
}  // namespace barsim::plant::test
