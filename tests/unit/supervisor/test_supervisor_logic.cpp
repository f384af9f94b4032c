// The supervisor's logic with a fake transport: the run it announces, the
// events it issues before each time grant (by the grant's horizon), when it
// grants again, the phases it says, and how it waits for the others and ends.
#include "supervisor/supervisor_logic.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>
#include <vector>

#include "runtime/protocol/lifecycle.hpp"
#include "tests/unit/support/thrown.hpp"

namespace barsim::supervisor {
namespace {

struct Published {
  dds::Phase phase;
  std::int64_t step;
  std::string message;
};

class FakeTransport final : public SupervisorTransport {
 public:
  void announce(const dds::RunAnnouncement& run) override { announced.push_back(run); }
  void publish_setpoint(const SetpointEvent& e) override { written.push_back(fmt::format("setpoint {}", e.sequence)); }
  void publish_disturbance(const DisturbanceEvent& e) override {
    written.push_back(fmt::format("disturbance {}", e.sequence));
  }
  void publish_grant(const dds::TimeGrant& g) override {
    grants.push_back(g);
    written.push_back(fmt::format("grant {} ({} setpoints, {} disturbances)", g.horizon_step, g.setpoints_issued,
                                  g.disturbances_issued));
  }
  void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) override {
    statuses.push_back({phase, step, message});
  }
  void note(const std::string& line) override { notes.push_back(line); }
  const dds::PeerTable& peers() const override { return table; }
  std::optional<dds::RunAnnouncement> holder_of_the_run() const override { return holder; }

  /// A status sample from (role, id) of process `origin`.
  void hear(dds::Role role, dds::Phase phase, const std::string& message = "", const std::string& origin = "3@h",
            std::int64_t step = 0) {
    table.update({role, 0, 3, phase, step, origin, message}, {true, true, 0});
  }
  /// The status instance of (role, 0), heard before, went not-alive: it left or died.
  void lose(dds::Role role) { table.update({role, 0, 3, dds::Phase::kRunning, 0, "", ""}, {false, false, 0}); }

  std::vector<dds::RunAnnouncement> announced;
  std::vector<std::string> written;  ///< setpoints, disturbances and grants, in order
  std::vector<dds::TimeGrant> grants;
  std::vector<Published> statuses;
  std::vector<std::string> notes;
  dds::PeerTable table;
  std::optional<dds::RunAnnouncement> holder;
};

const Scenario& timeline() {
  static const Scenario scenario = load_scenario(BARSIM_SOURCE_DIR "/tests/unit/support/timeline.toml");
  return scenario;
}

const SupervisorIdentity kIdentity{"r1", 5, 77, "9@host", dds::ClockMode::kLockstep};

class SupervisorLogicTest : public ::testing::Test {
 protected:
  /// A 1 s horizon: 100 steps, granted again once the plant is 50 from the grant.
  SupervisorLogic make(bool recorder = true, double horizon = 1.0) {
    return SupervisorLogic(timeline(), {horizon, recorder}, kIdentity, transport);
  }
  FakeTransport transport;
};

TEST_F(SupervisorLogicTest, AnnouncesTheRunItsScenarioAndClockThenWaitsForThePlant) {
  SupervisorLogic logic = make();
  logic.announce(1234);
  ASSERT_EQ(transport.announced.size(), 1u);
  const dds::RunAnnouncement& run = transport.announced[0];
  EXPECT_EQ(run.run_id, "r1");
  EXPECT_EQ(run.incarnation, 77u);
  EXPECT_EQ(run.announced_ns, 1234);
  EXPECT_EQ(run.scenario_digest, timeline().digest);
  EXPECT_EQ(run.supervisor, "9@host");
  EXPECT_EQ(run.scenario, "timeline");
  EXPECT_EQ(run.clock, dds::ClockMode::kLockstep);
  EXPECT_EQ(run.control_period, 0.01);
  EXPECT_EQ(run.last_step, 200);
  EXPECT_EQ(run.setpoints_total, 3u);
  EXPECT_EQ(run.disturbances_total, 2u);
  EXPECT_TRUE(run.recorder);
  make(false).announce(1234);
  EXPECT_FALSE(transport.announced.at(1).recorder) << "a run without a recorder says so";
  EXPECT_EQ(transport.notes, (std::vector<std::string>{"run r1 on domain 5", "run r1 on domain 5"}));
  ASSERT_EQ(transport.statuses.size(), 2u);
  EXPECT_EQ(transport.statuses[0].phase, dds::Phase::kStarting);
  EXPECT_EQ(transport.statuses[0].message, "waiting for the plant");
  EXPECT_TRUE(transport.written.empty()) << "nothing is issued before everyone is ready";
}

TEST_F(SupervisorLogicTest, WaitsForAReadyPlantAndAReadyRecorder) {
  const SupervisorLogic logic = make();
  EXPECT_EQ(logic.missing(), (std::vector<std::string>{"plant", "recorder"}));
  transport.hear(dds::Role::kPlant, dds::Phase::kStarting);
  EXPECT_EQ(logic.missing(), (std::vector<std::string>{"plant", "recorder"}));
  transport.hear(dds::Role::kPlant, dds::Phase::kReady);
  EXPECT_EQ(logic.missing(), (std::vector<std::string>{"recorder"}));
  transport.hear(dds::Role::kRecorder, dds::Phase::kRunning);
  EXPECT_TRUE(logic.missing().empty());

  FakeTransport alone;
  const SupervisorLogic unrecorded(timeline(), {1.0, false}, kIdentity, alone);
  EXPECT_EQ(unrecorded.missing(), (std::vector<std::string>{"plant"}));
  alone.hear(dds::Role::kPlant, dds::Phase::kRunning);
  EXPECT_TRUE(unrecorded.missing().empty()) << "a run without a recorder waits for no recorder";
}

TEST_F(SupervisorLogicTest, TheFirstGrantComesAfterEveryEventEffectiveByItsHorizon) {
  SupervisorLogic logic = make();
  EXPECT_EQ(logic.granted(), -1);
  logic.start();
  // Setpoints at steps 0 and 50, the pulse at step 100 (on the horizon); not the pulse at 120.
  EXPECT_EQ(transport.written, (std::vector<std::string>{"setpoint 1", "setpoint 2", "disturbance 1",
                                                         "grant 100 (2 setpoints, 1 disturbances)"}));
  EXPECT_DOUBLE_EQ(transport.grants[0].horizon_time, 1.0);
  EXPECT_EQ(logic.granted(), 100);
  EXPECT_EQ(transport.notes, (std::vector<std::string>{"everyone is ready; granting 1 s ahead"}));
}

TEST_F(SupervisorLogicTest, GrantsAgainOnceThePlantIsHalfAHorizonFromTheGrantUpToTheLastStep) {
  SupervisorLogic logic = make();
  logic.start();
  transport.written.clear();
  logic.on_progress(49);
  logic.advance();
  EXPECT_TRUE(transport.written.empty()) << "49 + 50 < 100: the grant is far enough ahead";
  logic.on_progress(50);
  logic.advance();
  EXPECT_EQ(transport.written,
            (std::vector<std::string>{"setpoint 3", "disturbance 2", "grant 150 (3 setpoints, 2 disturbances)"}));
  logic.advance();
  EXPECT_EQ(transport.grants.size(), 2u) << "no new grant without progress";
  logic.on_progress(120);
  logic.advance();
  ASSERT_EQ(transport.grants.size(), 3u);
  EXPECT_EQ(transport.grants[2].horizon_step, 200) << "never beyond the run's last step";
  EXPECT_EQ(transport.grants[2].setpoints_issued, 3u);
  EXPECT_EQ(transport.grants[2].disturbances_issued, 2u);
  logic.on_progress(199);
  logic.advance();
  EXPECT_EQ(transport.grants.size(), 3u) << "the last step is granted: nothing more to grant";
}

TEST_F(SupervisorLogicTest, AHorizonLongerThanTheRunGrantsItAllAtOnce) {
  SupervisorLogic logic = make(true, 10.0);
  EXPECT_EQ(logic.horizon_steps(), 1000);
  logic.start();
  EXPECT_EQ(transport.written, (std::vector<std::string>{"setpoint 1", "setpoint 2", "setpoint 3", "disturbance 1",
                                                         "disturbance 2", "grant 200 (3 setpoints, 2 disturbances)"}));
  EXPECT_EQ(transport.notes, (std::vector<std::string>{"everyone is ready; granting 10 s ahead"}));
}

TEST_F(SupervisorLogicTest, AHorizonShorterThanAStepGrantsOneStepAhead) {
  EXPECT_EQ(make(true, 0.001).horizon_steps(), 1);
}

TEST_F(SupervisorLogicTest, SaysEachPhaseOfTheTimelineOnceAsThePlantEntersIt) {
  SupervisorLogic logic = make(true, 10.0);
  logic.start();
  const auto said = [&](std::int64_t step) {
    transport.statuses.clear();
    logic.on_progress(step);
    logic.advance();
    std::vector<std::string> out;
    for (const Published& p : transport.statuses) {
      EXPECT_EQ(p.phase, dds::Phase::kRunning);
      EXPECT_EQ(p.step, step);
      out.push_back(p.message);
    }
    return out;
  };
  using Said = std::vector<std::string>;
  EXPECT_EQ(said(0), Said{"phase: setpoint 1 of 3"});
  EXPECT_EQ(said(49), Said{});
  EXPECT_EQ(said(50), Said{"phase: step right"}) << "a labelled setpoint is named by its label";
  EXPECT_EQ(said(100), Said{"phase: push"});
  EXPECT_EQ(said(120), Said{"phase: disturbance 2 of 2"});
  EXPECT_EQ(said(149), Said{});
  EXPECT_EQ(said(150), Said{"phase: setpoint 3 of 3"});
}

TEST_F(SupervisorLogicTest, FollowsThePlantUntilItIsDoneAndWaitsWhileItIsPaused) {
  SupervisorLogic logic = make();
  transport.hear(dds::Role::kPlant, dds::Phase::kRunning);
  EXPECT_FALSE(logic.finished());
  EXPECT_FALSE(logic.held());
  transport.hear(dds::Role::kPlant, dds::Phase::kPaused);
  EXPECT_TRUE(logic.held());
  EXPECT_FALSE(logic.finished());
  logic.on_progress(57);
  EXPECT_EQ(logic.plant_step(), 57);
  EXPECT_EQ(logic.stall_reason(40.0), "the plant made no progress for 40 s (at step 57)");
  transport.hear(dds::Role::kPlant, dds::Phase::kDone);
  EXPECT_TRUE(logic.finished());
}

TEST_F(SupervisorLogicTest, StopsWhenAPeerEndsTheRunOrThePlantIsGone) {
  const SupervisorLogic logic = make();
  transport.hear(dds::Role::kPlant, dds::Phase::kRunning);
  EXPECT_NO_THROW(logic.check_the_peers());
  transport.hear(dds::Role::kRecorder, dds::Phase::kRunning, "", "4@h");
  transport.lose(dds::Role::kRecorder);
  EXPECT_NO_THROW(logic.check_the_peers()) << "the plant pauses for a lost recorder";
  transport.lose(dds::Role::kPlant);
  EXPECT_EQ(test::thrown<std::runtime_error>([&] { logic.check_the_peers(); }),
            "supervisor: stopping because the plant (3@h) is gone: its liveliness lapsed")
      << "a lost plant ends the run";

  FakeTransport failed;
  failed.hear(dds::Role::kPlant, dds::Phase::kFailed, "vehicle 2's agent gave no command");
  EXPECT_EQ(
      test::thrown<std::runtime_error>([&] { SupervisorLogic(timeline(), {}, kIdentity, failed).check_the_peers(); }),
      "supervisor: stopping because plant failed: vehicle 2's agent gave no command")
      << "a failed plant ends the run";

  FakeTransport interrupted;
  interrupted.hear(dds::Role::kPlant, dds::Phase::kInterrupted, "plant: interrupted");
  EXPECT_EQ(test::thrown<dds::Interrupted>(
                [&] { SupervisorLogic(timeline(), {}, kIdentity, interrupted).check_the_peers(); }),
            "supervisor: stopping because the plant was interrupted");
}

TEST_F(SupervisorLogicTest, LeavesARunThatAnotherSupervisorAnnouncedFirst) {
  const SupervisorLogic logic = make();
  EXPECT_NO_THROW(logic.check_the_place()) << "nobody holds the run id yet";
  dds::RunAnnouncement own;
  own.incarnation = 77;
  transport.holder = own;
  EXPECT_NO_THROW(logic.check_the_place()) << "this supervisor holds it";
  dds::RunAnnouncement other;
  other.incarnation = 78;
  other.supervisor = "12@other";
  other.scenario = "experiment";
  transport.holder = other;
  EXPECT_EQ(test::thrown<dds::PlaceTaken>([&] { logic.check_the_place(); }),
            "supervisor: run r1 on domain 5 is taken: its supervisor is 12@other (scenario \"experiment\"), "
            "which announced it first; this process takes no part (give it another --run-id)")
      << "the later supervisor leaves";
}

TEST_F(SupervisorLogicTest, LeavesALockstepRunWhosePlantRunsBeforeItsFirstGrant) {
  // The newcomer heard the plant before the supervisor that grants it
  // steps (discovery has no order): a lockstep plant runs only once
  // granted, so it leaves before issuing anything.
  SupervisorLogic logic = make();
  logic.announce(1000);
  transport.hear(dds::Role::kPlant, dds::Phase::kReady, "", "3@h");
  transport.hear(dds::Role::kRecorder, dds::Phase::kReady, "", "4@h");
  EXPECT_NO_THROW(logic.check_the_place()) << "ready: waiting for this supervisor's grant";
  transport.hear(dds::Role::kPlant, dds::Phase::kRunning, "", "3@h", 812);
  EXPECT_TRUE(logic.missing().empty());
  EXPECT_EQ(test::thrown<dds::PlaceTaken>([&] { logic.check_the_place(); }),
            "supervisor: run r1 on domain 5 is taken: its plant is 3@h (running at step 812), granted by a supervisor "
            "not heard yet; this process takes no part (a run has one supervisor: give this process another "
            "--run-id, or none for a new run)");
  EXPECT_TRUE(transport.grants.empty());

  FakeTransport realtime;
  realtime.hear(dds::Role::kPlant, dds::Phase::kRunning, "", "3@h", 812);
  SupervisorIdentity clock = kIdentity;
  clock.clock = dds::ClockMode::kRealtime;
  EXPECT_NO_THROW(SupervisorLogic(timeline(), {}, clock, realtime).check_the_place())
      << "a realtime plant runs on the clock, from its announcement on";
}

TEST_F(SupervisorLogicTest, ASupervisorThatLearnsMidRunThatAnotherAnnouncedFirstLeavesAtOnce) {
  // Its own grants set the plant running: that is no reason to leave. An
  // announcement heard late that holds the run id is.
  SupervisorLogic logic = make();
  logic.announce(1000);
  transport.hear(dds::Role::kPlant, dds::Phase::kReady);
  transport.hear(dds::Role::kRecorder, dds::Phase::kReady, "", "4@h");
  logic.check_the_place();
  logic.start();
  transport.hear(dds::Role::kPlant, dds::Phase::kRunning, "", "3@h", 60);
  logic.on_progress(60);
  EXPECT_NO_THROW(logic.advance());
  dds::RunAnnouncement other;
  other.incarnation = 78;
  other.supervisor = "12@other";
  other.scenario = "experiment";
  transport.holder = other;
  const size_t written = transport.written.size();
  logic.on_progress(70);
  EXPECT_THAT(test::thrown<dds::PlaceTaken>([&] { logic.advance(); }),
              ::testing::HasSubstr("supervisor: run r1 on domain 5 is taken: its supervisor is 12@other"));
  EXPECT_EQ(transport.written.size(), written) << "nothing more issued";
  transport.hear(dds::Role::kRecorder, dds::Phase::kDone, "", "4@h");
  EXPECT_THROW(logic.recorder_done(), dds::PlaceTaken) << "nor does it end as if the run were its own";
}

TEST_F(SupervisorLogicTest, EndsOnceTheRecorderHasWrittenTheRun) {
  SupervisorLogic logic = make();
  transport.hear(dds::Role::kPlant, dds::Phase::kDone);
  transport.hear(dds::Role::kRecorder, dds::Phase::kRunning, "", "4@h");
  EXPECT_FALSE(logic.recorder_done());
  transport.hear(dds::Role::kRecorder, dds::Phase::kDone, "", "4@h");
  EXPECT_TRUE(logic.recorder_done());
  EXPECT_EQ(logic.finish(), "the run is over");
  EXPECT_EQ(transport.notes, (std::vector<std::string>{"the run is over (200 steps)"}));

  FakeTransport alone;
  EXPECT_TRUE(SupervisorLogic(timeline(), {1.0, false}, kIdentity, alone).recorder_done())
      << "without a recorder the run is over with the plant's DONE";
}

TEST_F(SupervisorLogicTest, ALostRecorderIsWaitedForUntilThePlantHasLeftToo) {
  const SupervisorLogic logic = make();
  transport.hear(dds::Role::kPlant, dds::Phase::kDone);
  transport.hear(dds::Role::kRecorder, dds::Phase::kRunning, "", "4@h");
  transport.lose(dds::Role::kRecorder);
  EXPECT_FALSE(logic.recorder_done()) << "it may be stopped and come back while the plant waits for it";
  transport.lose(dds::Role::kPlant);
  EXPECT_EQ(test::thrown<std::runtime_error>([&] { logic.recorder_done(); }),
            "supervisor: the recorder (4@h) is gone: its liveliness lapsed, and the plant has left: the run "
            "ended without this process hearing how")
      << "nobody is left to say how the run ended";
}

}  // namespace
}  // namespace barsim::supervisor
