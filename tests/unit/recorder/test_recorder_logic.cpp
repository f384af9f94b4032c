// The recorder's logic with a fake transport: every branch that otherwise
// needs a live run (rows out of order, a batch sent again, rows the plant
// reported lost, the plant's DONE with rows missing, the plant's own end).
#include "recorder/recorder_logic.hpp"
#include "tests/unit/support/small_scenario.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>

#include "core/run/closed_loop.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/watchdog.hpp"
#include "tests/unit/support/thrown.hpp"

namespace barsim::recorder {
namespace {

const std::string kScenario = test::small_world_and_gains() + R"(
[simulation]
duration = 0.05
[[timeline.setpoint]]
time = 0.0
position = [0.0, 0.0, 1.0]
)";

class FakeTransport : public RecorderTransport {
 public:
  void drain() override {
    if (in_the_readers) std::exchange(in_the_readers, {})();
  }
  const dds::PeerStatus* plant() const override { return plant_status ? &*plant_status : nullptr; }
  std::optional<std::string> plant_lost() const override { return lost; }
  void confirm(std::int64_t rows) override { confirmed.push_back(rows); }

  void plant_in(dds::Phase phase, std::string message = "") {
    plant_status.emplace();
    plant_status->phase = phase;
    plant_status->message = std::move(message);
  }

  std::function<void()> in_the_readers;  ///< what the next drain() delivers
  std::optional<dds::PeerStatus> plant_status;
  std::optional<std::string> lost;
  std::vector<std::int64_t> confirmed;
};

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class RecorderLogicTest : public testing::Test {
 protected:
  RecorderLogicTest() {
    std::filesystem::remove_all(dir_);
    ClosedLoopSimulation(scenario_).run([&](const StepRecord& r) { records_.push_back(r); });
    logic_.start(dir_ / "run");
  }
  ~RecorderLogicTest() override { std::filesystem::remove_all(dir_); }

  std::int64_t last_step() const { return scenario_.simulation.steps(); }
  /// State k as the plant sends it: the commands held over step k-1.
  dds::PlantSample state(std::int64_t k) const {
    const StepRecord& r = records_.at(static_cast<size_t>(k));
    dds::PlantSample s;
    s.step = k;
    s.t = r.t;
    s.x = r.x;
    s.tension = r.tension;
    s.residual = r.residual;
    s.cables = r.cables;
    if (k > 0) {
      for (size_t j = 0; j < kVehicles; ++j)
        s.held[j] = {k - 1, 0.001, records_[static_cast<size_t>(k - 1)].command[j]};
    }
    return s;
  }
  /// After the final state: the answers to it.
  dds::PlantSample epilogue() const {
    dds::PlantSample s = state(last_step());
    s.flags = dds::kStateEpilogue;
    for (size_t j = 0; j < kVehicles; ++j) s.held[j] = {last_step(), 0.001, records_.back().command[j]};
    return s;
  }
  /// A batch of states (kEpilogue for the epilogue), delivered, then the follow loop's turn.
  static constexpr std::int64_t kEpilogue = -1;
  void deliver(std::initializer_list<std::int64_t> steps) {
    logic_.on_states(batch(steps));
    logic_.advance();
  }
  dds::StateBatch batch(std::initializer_list<std::int64_t> steps) const {
    dds::StateBatch b;
    for (const std::int64_t k : steps) b.states.push_back(k == kEpilogue ? epilogue() : state(k));
    return b;
  }
  void rows_lost(std::int64_t first, std::int64_t last) {
    dds::Incident m;
    m.step = first;
    m.t = static_cast<double>(first) * scenario_.simulation.control_period;
    m.kind = dds::IncidentKind::kRowsLost;
    m.message = "states dropped before it confirmed them";
    m.last_step = last;
    logic_.on_incident(m);
  }
  nlohmann::json summary() const { return nlohmann::json::parse(std::ifstream(dir_ / "run" / "summary.json")); }
  /// The step column (the 51st) of trajectory.csv.
  std::vector<std::int64_t> recorded_steps() const {
    std::ifstream in(dir_ / "run" / "trajectory.csv");
    std::vector<std::int64_t> steps;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::size_t at = 0;
      for (int comma = 0; comma < 50; ++comma) at = line.find(',', at) + 1;
      steps.push_back(std::stoll(line.substr(at, line.find(',', at) - at)));
    }
    return steps;
  }
  /// trajectory.csv as barsim sim writes it from the same records.
  std::string sim_trajectory() const {
    const auto sim = dir_ / "sim";
    RunRecorder recorder(scenario_, sim);
    for (const StepRecord& r : records_) recorder.add(r);
    recorder.finish(RunOutcome::completed(), nlohmann::json::object());
    return file_text(sim / "trajectory.csv");
  }

  const std::filesystem::path dir_ =
      std::filesystem::temp_directory_path() /
      ("barsim_test_recorder_logic_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
  const Scenario scenario_ = parse_scenario(kScenario, "r.toml");
  std::vector<StepRecord> records_;
  FakeTransport transport_;
  RecorderLogic logic_{scenario_, RunFacts{"run-7", dds::ClockMode::kLockstep, 3, 99}, transport_};
};

TEST_F(RecorderLogicTest, ACompleteRunIsCompletedAndItsRowsAreThoseOfSim) {
  ASSERT_EQ(last_step(), 5);
  deliver({0, 1, 2});
  EXPECT_EQ(logic_.progress(), 2) << "row 2 waits for state 3, which carries its commands";
  EXPECT_EQ(transport_.confirmed, (std::vector<std::int64_t>{2}));
  deliver({3, 4, 5, kEpilogue});
  logic_.advance();
  EXPECT_EQ(transport_.confirmed, (std::vector<std::int64_t>{2, 6})) << "confirmed when it changed only";
  transport_.plant_in(dds::Phase::kDone, "done");
  EXPECT_TRUE(logic_.plant_done());
  EXPECT_EQ(logic_.ended_early(), std::nullopt);
  const RunOutcome outcome = logic_.complete();
  EXPECT_EQ(outcome.status, RunStatus::kCompleted);
  const nlohmann::json s = summary();
  EXPECT_EQ(s["status"], "completed");
  EXPECT_TRUE(s["failed_process"].is_null());
  EXPECT_TRUE(s["reason"].is_null());
  EXPECT_EQ(s["run_id"], "run-7");
  EXPECT_EQ(s["clock"], "lockstep");
  EXPECT_EQ(s["rows"], 6);
  EXPECT_EQ(s["steps"], 5);
  EXPECT_TRUE(s["missing_rows"].empty());
  EXPECT_EQ(file_text(dir_ / "run" / "trajectory.csv"), sim_trajectory());
}

TEST_F(RecorderLogicTest, ARecorderThePlantDoesNotRecordToLeavesBeforeItWritesASummary) {
  // Discovery let it find the place free before it heard the recorder
  // holding it; the plant's progress names the one it records to.
  deliver({0, 1, 2});
  logic_.on_progress(dds::Progress{250, 2.5, 0});
  EXPECT_NO_THROW(logic_.check_the_place()) << "the plant has no recorder yet";
  logic_.on_progress(dds::Progress{250, 2.5, 99});
  EXPECT_NO_THROW(logic_.check_the_place()) << "this one";
  logic_.on_progress(dds::Progress{500, 5.0, 42});
  EXPECT_EQ(test::thrown<dds::PlaceTaken>([&] { logic_.check_the_place(); }),
            "recorder: run run-7 on domain 3 is taken: its plant records to another recorder (incarnation 42); this "
            "process takes no part (a run has one recorder: give this process another --run-id)");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run" / "summary.json"));
}

TEST_F(RecorderLogicTest, TheCablesOfEachStateReachTheRunDirectoryAsInSim) {
  records_[2].cables.taut = {true, false};
  records_[2].cables.events[0] = CableEvent{0.0123, 1, CableEventKind::kSlack, 0.0, 0.0, false};
  records_[2].cables.event_count = 1;
  records_[3].cables.taut = {true, false};
  records_[4].cables.impulse = {0.0, 0.83};
  records_[4].cables.events[0] = CableEvent{0.0375, 1, CableEventKind::kSnap, 0.83, 1.2, true};
  records_[4].cables.event_count = 1;
  deliver({0, 1, 2, 3, 4, 5, kEpilogue});
  transport_.plant_in(dds::Phase::kDone);
  EXPECT_EQ(logic_.complete().status, RunStatus::kCompleted);
  EXPECT_EQ(file_text(dir_ / "run" / "trajectory.csv"), sim_trajectory());
  EXPECT_EQ(file_text(dir_ / "run" / "events.csv"), file_text(dir_ / "sim" / "events.csv"));
  const nlohmann::json cables = summary()["cables"];
  ASSERT_EQ(cables["slack_intervals"].size(), 1u);
  EXPECT_EQ(cables["slack_intervals"][0],
            nlohmann::json({{"cable", 2}, {"start_s", 0.0123}, {"end_s", 0.0375}, {"duration_s", 0.0375 - 0.0123}}));
  EXPECT_EQ(cables["snap_count"], 1);
}

TEST_F(RecorderLogicTest, AStateWithCableFieldsNoPlantSendsIsRefusedNamingIt) {
  const auto refused = [&](const std::function<void(CableStep&)>& spoil, const std::string& why) {
    dds::StateBatch b = batch({0, 1, 2});
    spoil(b.states[2].cables);
    try {
      logic_.on_states(b);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "refused the plant's state 2: " + why);
    }
  };
  refused([](CableStep& c) { c.event_count = kMaxCableEvents + 1; }, "cable event count 9 (expected 0 to 8)");
  refused([](CableStep& c) { c.event_count = -1; }, "cable event count -1 (expected 0 to 8)");
  refused(
      [](CableStep& c) {
        c.event_count = 2;
        c.events[1].cable = 2;
      },
      "cable event 2 is of cable index 2 (expected 0 to 1)");
  refused(
      [](CableStep& c) {
        c.event_count = 1;
        c.events[0].kind = static_cast<CableEventKind>(3);
      },
      "cable event 1 is of kind 3 (expected 1, slack, or 2, snap)");
  refused(
      [](CableStep& c) {
        c.event_count = 1;
        c.events[0].energy_lost = std::numeric_limits<double>::quiet_NaN();
      },
      "cable event 1 has non-finite values (expected finite numbers)");
  refused([](CableStep& c) { c.impulse[0] = std::numeric_limits<double>::infinity(); },
          "non-finite cable impulses (expected finite numbers)");
  // What follows the events it counts is not read.
  dds::StateBatch b = batch({0, 1, 2, 3});
  b.states[2].cables.events[5].cable = 7;
  EXPECT_NO_THROW(logic_.on_states(b));
}

TEST_F(RecorderLogicTest, RowsOutOfOrderAreWrittenInStepOrder) {
  deliver({3, 4, 5, kEpilogue});
  EXPECT_EQ(logic_.progress(), 0);
  EXPECT_EQ(transport_.confirmed, (std::vector<std::int64_t>{0})) << "no row recorded yet";
  deliver({0, 1, 2});
  EXPECT_EQ(logic_.progress(), 6);
  EXPECT_EQ(transport_.confirmed, (std::vector<std::int64_t>{0, 6}));
  transport_.plant_in(dds::Phase::kDone);
  EXPECT_EQ(logic_.complete().status, RunStatus::kCompleted);
  EXPECT_EQ(recorded_steps(), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(file_text(dir_ / "run" / "trajectory.csv"), sim_trajectory());
}

TEST_F(RecorderLogicTest, ABatchSentAgainIsRecordedOnce) {
  deliver({0, 1, 2});
  deliver({0, 1, 2, 3});  // the plant sends its kept states again after a gap
  deliver({3, 4});        // and a state still pending
  deliver({4, 5, kEpilogue});
  transport_.plant_in(dds::Phase::kDone);
  EXPECT_EQ(logic_.complete().status, RunStatus::kCompleted);
  EXPECT_EQ(recorded_steps(), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(file_text(dir_ / "run" / "trajectory.csv"), sim_trajectory());
}

TEST_F(RecorderLogicTest, RowsThePlantReportedLostAreMissingAndNeverSucceed) {
  rows_lost(2, 3);
  deliver({0, 1});
  EXPECT_EQ(logic_.progress(), 1) << "state 2 may still come: a later state has not";
  deliver({4, 5, kEpilogue});
  // Row 1 needs state 2, rows 2 and 3 their own: lost, they do not hold the rest.
  EXPECT_EQ(logic_.progress(), 6);
  ASSERT_EQ(logic_.missing().size(), 1u);
  EXPECT_EQ((std::pair{logic_.missing()[0].first, logic_.missing()[0].last}),
            (std::pair<std::int64_t, std::int64_t>{1, 3}));
  transport_.plant_in(dds::Phase::kDone);
  const RunOutcome outcome = logic_.complete();
  EXPECT_EQ(outcome.status, RunStatus::kFailed);
  EXPECT_EQ(outcome.failed_process, "recorder");
  EXPECT_EQ(outcome.reason,
            "the recording misses the rows of steps 1 to 3 (3 rows): the plant dropped states before this recorder "
            "confirmed them");
  const nlohmann::json s = summary();
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["failed_process"], "recorder");
  EXPECT_EQ(s["reason"], outcome.reason);
  EXPECT_EQ(s["missing_rows"], nlohmann::json::parse("[[1, 3]]"));
  EXPECT_EQ(s["incidents"][0]["kind"], "rows lost");
  EXPECT_EQ(recorded_steps(), (std::vector<std::int64_t>{0, 4, 5}));
}

TEST_F(RecorderLogicTest, ALostStateThatArrivedAllTheSameIsRecorded) {
  rows_lost(2, 2);
  deliver({0, 1, 2, 3, 4, 5, kEpilogue});
  transport_.plant_in(dds::Phase::kDone);
  EXPECT_EQ(logic_.complete().status, RunStatus::kCompleted);
  EXPECT_TRUE(logic_.missing().empty());
}

TEST_F(RecorderLogicTest, ThePlantsDoneWithRowsMissingFailsNamingTheLastRowHeld) {
  deliver({0, 1, 2});
  transport_.plant_in(dds::Phase::kDone);
  const RunOutcome outcome = logic_.complete();
  EXPECT_EQ(outcome.status, RunStatus::kFailed);
  EXPECT_EQ(outcome.failed_process, "recorder");
  EXPECT_EQ(outcome.reason, "the plant reported the run done, but this recorder holds the rows up to 1 of 5");
  const RunOutcome read = outcome_from_json(summary());
  EXPECT_EQ(read.status, RunStatus::kFailed);
  EXPECT_EQ(read.reason, outcome.reason);
  EXPECT_EQ(summary()["rows"], 2);
}

TEST_F(RecorderLogicTest, AFailedRunWritesTheRowsBeyondAGapAndNotesTheGap) {
  deliver({0, 1, 3, 4});
  EXPECT_EQ(logic_.progress(), 1);
  transport_.plant_in(dds::Phase::kDone);
  EXPECT_EQ(logic_.complete().reason, "the plant reported the run done, but this recorder holds the rows up to 0 of 5");
  EXPECT_EQ(recorded_steps(), (std::vector<std::int64_t>{0, 3}));
  EXPECT_EQ(summary()["missing_rows"], nlohmann::json::parse("[[1, 2]]"));
}

TEST_F(RecorderLogicTest, WhatIsStillInTheReadersIsRecordedAtTheEnd) {
  deliver({0, 1, 2, 3});
  transport_.in_the_readers = [&] { logic_.on_states(batch({4, 5, kEpilogue})); };
  transport_.plant_in(dds::Phase::kDone);
  EXPECT_EQ(logic_.complete().status, RunStatus::kCompleted);
  EXPECT_EQ(summary()["rows"], 6);
}

struct PlantEnd {
  dds::Phase phase;
  std::string message;
  RunOutcome expected;
};

TEST_F(RecorderLogicTest, ThePlantsEndIsTheRunsOutcome) {
  const std::string lapsed = "the plant (4290@host) is gone: its liveliness lapsed";
  const std::vector<PlantEnd> ends{
      {dds::Phase::kStopped, "cable 1 went slack in the step to t = 0.030 s",
       RunOutcome::stopped("cable 1 went slack in the step to t = 0.030 s")},
      {dds::Phase::kInterrupted, "plant: interrupted", RunOutcome::interrupted()},
      {dds::Phase::kFailed, "plant: vehicle 2 was lost at step 3 and no agent rejoined within 2 s",
       RunOutcome::failed("plant", "plant: vehicle 2 was lost at step 3 and no agent rejoined within 2 s")},
  };
  for (const PlantEnd& end : ends) {
    transport_.plant_in(end.phase, end.message);
    const std::optional<RunOutcome> outcome = logic_.ended_early();
    ASSERT_TRUE(outcome) << dds::phase_name(end.phase);
    EXPECT_EQ(*outcome, end.expected) << dds::phase_name(end.phase);
  }
  transport_.lost = lapsed;  // a loss that stands is the plant's end, whatever it said last
  EXPECT_EQ(logic_.ended_early(), RunOutcome::failed("plant", lapsed));
  transport_.lost.reset();
  for (const dds::Phase going_on : {dds::Phase::kReady, dds::Phase::kRunning, dds::Phase::kPaused, dds::Phase::kDone}) {
    transport_.plant_in(going_on);
    EXPECT_EQ(logic_.ended_early(), std::nullopt) << dds::phase_name(going_on);
  }
  transport_.plant_status.reset();
  EXPECT_EQ(logic_.ended_early(), std::nullopt) << "before the plant was heard";
}

TEST_F(RecorderLogicTest, ThePlantStoppedEarlyWritesWhatArrivedWithItsReason) {
  deliver({0, 1, 2});
  transport_.plant_in(dds::Phase::kStopped, "cable 1 went slack");
  logic_.finish(*logic_.ended_early());
  const nlohmann::json s = summary();
  EXPECT_EQ(s["status"], "stopped");
  EXPECT_EQ(s["reason"], "cable 1 went slack");
  EXPECT_TRUE(s["failed_process"].is_null());
  EXPECT_EQ(s["rows"], 2);
}

TEST_F(RecorderLogicTest, ThePausedPlantHoldsTheWatchdog) {
  EXPECT_FALSE(logic_.plant_held());
  transport_.plant_in(dds::Phase::kPaused);
  EXPECT_TRUE(logic_.plant_held());
  EXPECT_FALSE(logic_.plant_done());
  EXPECT_EQ(logic_.stall(4.0), "no new step for 4 s (have 0 of 6)");
}

TEST_F(RecorderLogicTest, HowTheRecorderItselfEndedIsTheOutcomeAndOnlyTheFirstIsWritten) {
  const std::vector<std::pair<std::function<void(RecorderLogic&)>, RunOutcome>> ends{
      {[](RecorderLogic& l) { l.end(dds::Phase::kInterrupted, dds::Interrupted("recorder: interrupted")); },
       RunOutcome::interrupted()},
      {[](RecorderLogic& l) { l.end(dds::Phase::kFailed, dds::WatchdogExpired("recorder: no new step for 4 s")); },
       RunOutcome::stalled()},
      {[](RecorderLogic& l) { l.end(dds::Phase::kFailed, std::runtime_error("cannot write trajectory.csv")); },
       RunOutcome::failed("recorder", "cannot write trajectory.csv")},
  };
  for (const auto& [end, expected] : ends) {
    RecorderLogic logic(scenario_, RunFacts{"run-7", dds::ClockMode::kRealtime, 3, 99}, transport_);
    logic.start(dir_ / "run");
    end(logic);
    EXPECT_EQ(outcome_from_json(summary()).reason, expected.reason);
    EXPECT_EQ(summary()["status"], status_name(expected.status));
    EXPECT_EQ(summary()["clock"], "realtime");
    logic.finish(RunOutcome::completed());
    EXPECT_EQ(summary()["status"], status_name(expected.status)) << "written once";
  }
}

}  // namespace
}  // namespace barsim::recorder
