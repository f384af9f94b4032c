// The plant and the recorder: a recorder lost and back, the recording
// window, states dropped, the hand-over, on a fake transport.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "runtime/protocol/watchdog.hpp"
#include "tests/unit/plant/plant_harness.hpp"

namespace barsim::plant::test {
namespace {

using ::testing::ElementsAre;

std::vector<std::int64_t> steps_of(const std::vector<PlantLogic::Buffer::SharedBatch>& batches) {
  std::vector<std::int64_t> steps;
  for (const auto& batch : batches) {
    for (const dds::PlantSample& s : *batch) steps.push_back(s.step);
  }
  return steps;
}

/// A recording lockstep run at state 6, states 0..3 sent in one batch and rows 0 and 1 confirmed.
struct Recording : ::testing::Test {
  Recording() {
    h.start(true);
    h.recorder(dds::Phase::kRunning);
    h.answer_up_to(5);
    sent = h.recording.take_unsent();
    h.logic.on_recorded(dds::Recorded{40, 2});
    h.logic.react();
  }
  PlantHarness h{plant_scenario(20)};
  std::vector<PlantLogic::Buffer::SharedBatch> sent;
};

TEST(PlantProgress, NamesTheRecorderThePlantRecordsToOnceItHasOne) {
  // A second recorder that discovery let find the place free learns from
  // this that the run is not its own (recorder_logic.hpp).
  PlantHarness h(plant_scenario(20));
  h.start(true, 3);
  h.answer_up_to(3);
  ASSERT_EQ(h.transport.progress.back().step, 3) << "held up by the grant: it says where it is";
  EXPECT_EQ(h.transport.progress.back().recorder, 0u) << "no recorder heard yet";
  h.recorder(dds::Phase::kReady);
  h.logic.lockstep_turn();
  h.recorder(dds::Phase::kReady, true, 41);  // a second recorder: the first holds the place
  h.logic.lockstep_turn();
  h.grant(8);
  h.answer_up_to(8);
  ASSERT_EQ(h.transport.progress.back().step, 8);
  EXPECT_EQ(h.transport.progress.back().recorder, 40u);
}

TEST_F(Recording, KeepsTheRowsOfALostRecorderAndSendsThemAgainWhenItIsBack) {
  EXPECT_THAT(steps_of(sent), ElementsAre(0, 1, 2, 3));
  EXPECT_EQ(h.logic.step(), 6);
  h.recorder(dds::Phase::kRunning, false);
  h.logic.lockstep_turn();
  ASSERT_EQ(h.transport.incidents.size(), 1u);
  EXPECT_EQ(h.transport.incidents[0].kind, dds::IncidentKind::kLost);
  EXPECT_EQ(h.transport.incidents[0].vehicle_id, 0);
  EXPECT_EQ(h.transport.incidents[0].message,
            "the recorder 400@host was lost at step 6: its liveliness lapsed; keeping the rows from 2 for it (at most "
            "16384 states), paused for up to 60 s");
  EXPECT_EQ(h.transport.statuses.back().message, "paused at step 6: waiting for the recorder");
  EXPECT_FALSE(h.recording.has_unsent());

  h.transport.recorder_match = false;
  h.recorder(dds::Phase::kRunning);
  h.logic.lockstep_turn();
  EXPECT_EQ(h.transport.incidents.size(), 1u) << "back only once its reader matched again";
  h.transport.recorder_match = true;
  h.logic.lockstep_turn();
  ASSERT_EQ(h.transport.incidents.size(), 2u);
  EXPECT_EQ(h.transport.incidents[1].kind, dds::IncidentKind::kRejoined);
  EXPECT_EQ(h.transport.incidents[1].message,
            "the recorder 400@host is back at step 6: sending it the rows from 2 again");
  EXPECT_THAT(steps_of(h.recording.take_unsent()), ElementsAre(0, 1, 2, 3)) << "the kept rows, again";
  EXPECT_EQ(h.transport.statuses.back().phase, dds::Phase::kRunning);
  EXPECT_EQ(h.transport.statuses.back().message, "resumed at step 6");
}

TEST_F(Recording, FailsWhenTheLostRecorderDoesNotComeBackWithinTheRejoinTimeout) {
  h.recorder(dds::Phase::kRunning, false);
  h.logic.lockstep_turn();
  h.transport.wait(61.0);
  EXPECT_EQ(thrown_by<dds::WatchdogExpired>([&] { h.logic.lockstep_turn(); }),
            "plant: the recorder was lost at step 6 and did not come back within 60 s (--rejoin-timeout): rows "
            "from 2 on are not recorded");
}

TEST_F(Recording, ARunKeepsOneRecorder) {
  h.recorder(dds::Phase::kRunning, false);
  h.logic.lockstep_turn();
  h.recorder(dds::Phase::kRunning, true, 41);
  EXPECT_EQ(thrown_by<std::runtime_error>([&] { h.logic.lockstep_turn(); }),
            "plant: the recorder was replaced by 400@host at step 6: a run keeps one recorder (the rows before 2 "
            "are in the first one's directory)");
}

TEST_F(Recording, IgnoresConfirmationsFromAnotherRecorder) {
  h.logic.lockstep_turn();  // the plant learns which recorder takes part
  h.logic.on_recorded(dds::Recorded{41, 6});
  EXPECT_EQ(h.recording.acknowledged(), 2);
  h.logic.on_recorded(dds::Recorded{40, 6});
  EXPECT_EQ(h.recording.acknowledged(), 6);
}

TEST_F(Recording, SendsTheKeptRowsAgainWhenThePresentRecorderStopsConfirming) {
  h.logic.lockstep_turn();  // starts the retransmission timer
  h.transport.wait(1.9);
  h.logic.lockstep_turn();
  EXPECT_FALSE(h.recording.has_unsent());
  h.transport.wait(0.2);
  h.logic.lockstep_turn();
  EXPECT_THAT(steps_of(h.recording.take_unsent()), ElementsAre(0, 1, 2, 3));
  EXPECT_EQ(h.transport.logs.back(),
            "the recorder confirmed no row after 1 for 2.1 s, at step 6: sending it the rows from 2 again");
}

TEST(PlantRecording, TheRecordingWindowHoldsTheRunAndPausesItAfterASecond) {
  PlantConfig config;
  config.plant.recording_buffer = 256;  // the window: 128 states ahead of the rows confirmed
  PlantHarness h(plant_scenario(400), config);
  h.start(true);
  h.recorder(dds::Phase::kRunning);
  h.answer_up_to(300);
  EXPECT_EQ(h.logic.step(), 127);
  EXPECT_EQ(h.logic.stall_reason(127, 10.0),
            "the recorder confirmed no row after -1 within 10 s (step 128 waits for it)");
  h.logic.lockstep_turn();
  EXPECT_TRUE(h.transport.statuses.empty()) << "not a pause before a second";
  h.transport.wait(1.5);
  h.logic.lockstep_turn();
  ASSERT_EQ(h.transport.statuses.size(), 1u);
  EXPECT_EQ(h.transport.statuses[0].phase, dds::Phase::kPaused);
  EXPECT_EQ(h.transport.statuses[0].message,
            "paused at step 127: waiting for the recorder (it confirmed the rows up to -1)");
  h.logic.on_recorded(dds::Recorded{40, 100});
  h.logic.react();
  EXPECT_EQ(h.logic.step(), 128);
  h.logic.lockstep_turn();
  EXPECT_EQ(h.transport.statuses.back().message, "resumed at step 128");
}

TEST(PlantRecording, TheRecordingWindowFailsTheRunAfterTheRejoinTimeout) {
  PlantConfig config;
  config.plant.recording_buffer = 256;
  PlantHarness h(plant_scenario(400), config);
  h.start(true);
  h.recorder(dds::Phase::kRunning);
  h.answer_up_to(300);
  h.logic.lockstep_turn();
  h.transport.wait(1.5);
  h.logic.lockstep_turn();
  h.transport.wait(60.0);
  EXPECT_EQ(thrown_by<dds::WatchdogExpired>([&] { h.logic.lockstep_turn(); }),
            "plant: the recorder confirmed no row after -1 within 60 s (--rejoin-timeout), and the run waits for "
            "it at step 127");
}

TEST(PlantRecording, StatesDroppedBeforeTheRecorderConfirmedThemAreReportedAndFailTheRecording) {
  PlantConfig config = realtime_config(PlantOptions::LossPolicy::kHold);
  config.plant.recording_buffer = 256;
  PlantHarness h(plant_scenario(300), config);
  h.start(true);
  h.answer(0);
  while (h.logic.step() < 300) h.logic.step_realtime();
  h.logic.recorder().report_lost_rows();
  ASSERT_EQ(h.transport.incidents.size(), 1u);
  const dds::Incident& lost = h.transport.incidents[0];
  EXPECT_EQ(lost.kind, dds::IncidentKind::kRowsLost);
  EXPECT_EQ(lost.step, 0);
  EXPECT_EQ(lost.last_step, 43);
  EXPECT_DOUBLE_EQ(lost.t, 0.0);
  EXPECT_EQ(lost.message,
            "the recorder was away longer than the 256 states the plant keeps (--recording-buffer): states 0 to 43 "
            "were dropped before it confirmed them; the rows that need them are lost");
  h.logic.recorder().report_lost_rows();
  EXPECT_EQ(h.transport.incidents.size(), 1u) << "each range once";
  EXPECT_EQ(h.logic.recording_problem(),
            "the recording is not complete: the plant dropped states of steps 0 to 43 before the recorder confirmed "
            "them (it was away longer than the 256 states the plant keeps, --recording-buffer)");
}

TEST_F(Recording, TheHandOverSaysHowFarTheRecorderGot) {
  EXPECT_EQ(h.logic.recording_problem(), "the recorder confirmed rows 0 to 1 of 6 and no more within 10 s");
  h.recorder(dds::Phase::kFailed);
  EXPECT_EQ(h.logic.recording_problem(), "the recorder confirmed rows 0 to 1 of 6 and failed");
  h.recorder(dds::Phase::kFailed, false);
  h.logic.on_recorded(dds::Recorded{40, 6});
  EXPECT_TRUE(h.logic.recording_confirmed());
  EXPECT_EQ(h.logic.recording_problem(), std::nullopt);
}

TEST_F(Recording, TheHandOverOfARecorderAwaySaysItDidNotComeBack) {
  h.recorder(dds::Phase::kRunning, false);
  h.logic.recorder().watch(h.logic.step());
  EXPECT_TRUE(h.logic.recorder().away());
  EXPECT_EQ(h.logic.recording_problem(),
            "the recorder confirmed rows 0 to 1 of 6 and did not come back within 60 s (--rejoin-timeout)");
}

}  // namespace
}  // namespace barsim::plant::test
