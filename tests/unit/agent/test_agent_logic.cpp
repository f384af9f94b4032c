// The agent's logic with a fake transport and a law that says what it was
// given: the command for each state and step, the states it keeps and
// drops, lockstep's wait for the setpoints covering a step, a refused
// setpoint the run needs, losing the vehicle and being given it back (the
// rejoin from the plant's held onboard state), and the end of its part.
#include "bridge/agent_logic.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "bridge/kit_types.hpp"
#include "tests/unit/support/thrown.hpp"

namespace barsim::bridge {
namespace {

constexpr std::uint32_t kIncarnation = 41;

/// What the law was given for one state.
struct Call {
  std::int64_t step;
  std::uint32_t setpoint;
  std::optional<Onboard> resume_from;
  bool final;
};

/// Answers state k under setpoint s with the thrust (0, s, 10 + k).
class EchoLaw final : public Law {
 public:
  Command update(const State& state, const Setpoint& setpoint, const Vehicle&) override {
    calls.push_back({state.step, setpoint.sequence, state.resume_from, state.final});
    Command c;
    c.thrust = {0.0, static_cast<double>(setpoint.sequence), 10.0 + static_cast<double>(state.step)};
    return c;
  }
  std::vector<Call> calls;
};

struct Published {
  dds::Phase phase;
  std::int64_t step;
  std::string message;
};

class FakeTransport final : public AgentTransport {
 public:
  void publish_command(const dds::CommandSample& command) override { commands.push_back(command); }
  void publish_measurement(const dds::MeasurementSample& m) override { measurements.push_back(m); }
  void report_applied(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step) override {
    reports.push_back(fmt::format("{} {} applied at step {}", dds::report_name(kind), sequence, step));
  }
  void report_rejected(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step,
                       const std::string& reason) override {
    reports.push_back(fmt::format("{} {} rejected at step {}: {}", dds::report_name(kind), sequence, step, reason));
  }
  void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) override {
    statuses.push_back({phase, step, message});
  }
  void note(const std::string& line) override { notes.push_back(line); }
  void notify() override { ++notified; }
  const dds::PeerTable& peers() const override { return table; }

  /// The steps of the commands published, in order.
  std::vector<std::int64_t> steps() const {
    std::vector<std::int64_t> out;
    for (const auto& c : commands) out.push_back(c.step);
    return out;
  }
  void hear_plant(dds::Phase phase, const std::string& message = "") {
    table.update({dds::Role::kPlant, 0, 3, phase, 0, "3@h", message}, {true, true, 0});
  }

  std::vector<dds::CommandSample> commands;
  std::vector<dds::MeasurementSample> measurements;
  std::vector<std::string> reports;
  std::vector<Published> statuses;
  std::vector<std::string> notes;
  int notified = 0;
  dds::PeerTable table;
};

const Scenario& timeline() {
  static const Scenario scenario = load_scenario(BARSIM_SOURCE_DIR "/tests/unit/support/timeline.toml");
  return scenario;
}

dds::PlantSample state(std::int64_t k, std::uint32_t flags = 0) {
  dds::PlantSample s;
  s.step = k;
  s.t = static_cast<double>(k) * 0.01;
  s.flags = flags;
  return s;
}

dds::Assignment assignment(std::uint32_t incarnation, std::uint32_t epoch, const std::string& origin = "5@h") {
  return dds::Assignment{1, incarnation, origin, epoch};
}

dds::TimeGrant grant(std::int64_t horizon, std::uint32_t setpoints) {
  return dds::TimeGrant{horizon, static_cast<double>(horizon) * 0.01, setpoints, 0};
}

class AgentLogicTest : public ::testing::Test {
 protected:
  explicit AgentLogicTest(dds::ClockMode clock = dds::ClockMode::kLockstep)
      : vehicle(vehicle_of(timeline(), 0, "timeline.toml")),
        logic(timeline(), clock, kIncarnation, law, vehicle, transport) {}

  /// What the node's reaction does after each sample of a listener.
  template <typename Sample>
  void deliver(const Sample& m) {
    if constexpr (std::is_same_v<Sample, dds::PlantSample>) logic.on_state(m);
    if constexpr (std::is_same_v<Sample, SetpointEvent>) logic.on_setpoint(m);
    if constexpr (std::is_same_v<Sample, dds::TimeGrant>) logic.on_grant(m);
    if constexpr (std::is_same_v<Sample, dds::Assignment>) logic.on_assignment(m);
    logic.advance();
  }
  /// Assigned (epoch 1), answering, with setpoint 1 and a grant up to step 49.
  void fly() {
    deliver(assignment(kIncarnation, 1));
    ASSERT_EQ(logic.holder(), Holder::kThisAgent);
    logic.start_answering();
    deliver(timeline().setpoints[0]);
    deliver(grant(49, 1));
  }

  EchoLaw law;
  FakeTransport transport;
  Vehicle vehicle;
  AgentLogic logic;
};

class RealtimeAgentLogicTest : public AgentLogicTest {
 protected:
  RealtimeAgentLogicTest() : AgentLogicTest(dds::ClockMode::kRealtime) {}
};

TEST_F(AgentLogicTest, AnswersEachStateWithTheLawsCommandForThatStep) {
  fly();
  deliver(state(0));
  dds::PlantSample s1 = state(1);
  s1.held[0].step = 0;  // the plant holds the answer to state 0
  deliver(s1);
  ASSERT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1}));
  const dds::CommandSample& c = transport.commands[1];
  EXPECT_EQ(c.vehicle_id, 1);
  EXPECT_EQ(c.incarnation, kIncarnation);
  EXPECT_EQ(c.command.thrust, Vector3(0.0, 1.0, 11.0)) << "the law's thrust for state 1 under setpoint 1";
  EXPECT_EQ(transport.reports, (std::vector<std::string>{"setpoint 1 applied at step 0"}));
  EXPECT_EQ(logic.answered(), 1);
  EXPECT_EQ(logic.stage(), AgentStage::kFlying);
  EXPECT_FALSE(law.calls[0].resume_from) << "state 0 holds no previous answer: nothing to resume from";
  EXPECT_FALSE(law.calls[1].resume_from) << "state 1 holds this agent's own answer: it goes on";
  EXPECT_TRUE(transport.statuses.empty());
}

TEST_F(AgentLogicTest, KeepsTheStatesThatComeWhileItJoinsAndAnswersThemOnceAssigned) {
  deliver(state(0));
  deliver(timeline().setpoints[0]);
  deliver(grant(49, 1));
  EXPECT_EQ(logic.holder(), Holder::kNobody);
  deliver(assignment(kIncarnation, 1));
  EXPECT_TRUE(transport.commands.empty()) << "joining: nothing is answered before start_answering()";
  deliver(state(1));
  logic.start_answering();
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1}));
}

TEST_F(AgentLogicTest, AVehicleFlownByAnotherAgentIsNotItsOwn) {
  deliver(assignment(0, 1));
  EXPECT_EQ(logic.holder(), Holder::kNobody) << "a lost vehicle is free for the next agent";
  deliver(assignment(99, 2, "7@b"));
  EXPECT_EQ(logic.holder(), Holder::kAnotherAgent);
  EXPECT_EQ(logic.flown_by_another(3.0), "agent 1: refused: vehicle 1 is flown by agent 7@b (still live after 3 s)");
  deliver(dds::Assignment{2, kIncarnation, "", 3});
  EXPECT_EQ(logic.holder(), Holder::kAnotherAgent) << "vehicle 2's assignment is not this agent's";
}

TEST_F(AgentLogicTest, AnswersNothingAfterLosingTheVehicleUntilItIsGivenBack) {
  fly();
  for (std::int64_t k = 0; k <= 4; ++k) deliver(state(k));
  deliver(assignment(0, 1));
  EXPECT_EQ(logic.stage(), AgentStage::kAwaitingReturn);
  EXPECT_TRUE(logic.held()) << "its watchdog waits while the plant holds the vehicle for it";
  const std::string lost =
      "the plant lost vehicle 1 (this agent did not answer within its lease); waiting to be given it back";
  ASSERT_EQ(transport.statuses.size(), 1u);
  EXPECT_EQ(transport.statuses[0].phase, dds::Phase::kRunning);
  EXPECT_EQ(transport.statuses[0].step, 4);
  EXPECT_EQ(transport.statuses[0].message, lost);
  deliver(assignment(0, 1));
  EXPECT_EQ(transport.statuses.size(), 1u) << "said once";

  // The plant re-sends the current state, with the answer it holds (to state 4).
  dds::PlantSample s5 = state(5);
  s5.held[0].step = 4;
  s5.held[0].command.r_next = Vector3(0.0, 0.6, 0.8);
  s5.held[0].command.xi_next = 0.25;
  deliver(s5);
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));

  deliver(assignment(kIncarnation, 2));
  EXPECT_EQ(logic.stage(), AgentStage::kFlying);
  EXPECT_FALSE(logic.held());
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
  const Call& rejoin = law.calls.back();
  ASSERT_TRUE(rejoin.resume_from) << "the law resumes from the onboard state the plant held";
  EXPECT_EQ(rejoin.resume_from->r, (Vector{0.0, 0.6, 0.8}));
  EXPECT_EQ(rejoin.resume_from->xi, 0.25);
  EXPECT_EQ(transport.notes,
            (std::vector<std::string>{
                lost, "the plant gave vehicle 1 back",
                "rejoined at step 5: integrator and attitude re-initialised from the plant's state (xi = 0.25 m s, "
                "r = (0.0000, 0.6000, 0.8000))"}));
  EXPECT_EQ(transport.statuses.back().step, 5);
  EXPECT_EQ(transport.statuses.back().message, transport.notes.back());
  dds::PlantSample s6 = state(6);
  s6.held[0].step = 5;  // the answer it just gave
  deliver(s6);
  EXPECT_FALSE(law.calls.back().resume_from) << "only the first answer after the rejoin resumes";
}

TEST_F(AgentLogicTest, AVehicleTakenOverByAnotherAgentEndsItsPart) {
  fly();
  deliver(state(0));
  deliver(assignment(99, 2, "7@b"));
  deliver(state(1));
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0})) << "the vehicle is not this agent's any more";
  EXPECT_EQ(test::thrown<Refused>([&] { logic.check_the_run(); }),
            "agent 1: vehicle 1 was taken over by agent 7@b while this agent was not answering")
      << "another agent flies the vehicle";
}

TEST_F(AgentLogicTest, AStaleOrDuplicateStateIsNotAnsweredAgain) {
  fly();
  for (std::int64_t k = 0; k <= 3; ++k) deliver(state(k));
  deliver(state(3));
  deliver(state(2));
  deliver(state(3, dds::kStateEpilogue));
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1, 2, 3}));
  // Beyond the grant, state 50 waits; the plant re-sending it adds nothing.
  deliver(state(50));
  deliver(state(50));
  deliver(state(50, dds::kStateEpilogue));
  deliver(grant(99, 2));
  deliver(timeline().setpoints[1]);
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1, 2, 3, 50}));
  EXPECT_EQ(logic.done_report(), "done at step 50; 46 states skipped; 0 setpoints rejected");
}

TEST_F(AgentLogicTest, LockstepAnswersAStateOnceTheGrantAndItsSetpointsCoverIt) {
  fly();
  deliver(state(49));
  deliver(state(50));
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{49}));
  EXPECT_EQ(logic.stall_reason(20.0), "state 50 arrived but no time grant covering it within 20 s");
  deliver(grant(149, 2));
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{49})) << "setpoint 2 is issued but not in";
  EXPECT_EQ(logic.stall_reason(20.0), "state 50 arrived but not setpoint 2 (granted with 2 issued) within 20 s");
  deliver(timeline().setpoints[1]);
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{49, 50}));
  EXPECT_EQ(law.calls.back().setpoint, 2u) << "setpoint 2 is in force from its step, 50";
  EXPECT_EQ(transport.reports.back(), "setpoint 2 applied at step 50");
  EXPECT_EQ(logic.stall_reason(20.0), "no state from the plant within 20 s after step 50");
}

TEST_F(AgentLogicTest, ARefusedSetpointTheRunNeedsFailsItAfterTheGrace) {
  fly();
  deliver(state(0));
  SetpointEvent moved = timeline().setpoints[1];
  moved.time = 0.6;
  deliver(moved);
  const std::string problem = "it differs from this process's scenario: time 0.6 s instead of 0.5 s";
  EXPECT_EQ(transport.reports.back(), "setpoint 2 rejected at step 0: " + problem);
  EXPECT_EQ(transport.statuses.back().phase, dds::Phase::kRunning);
  EXPECT_EQ(transport.statuses.back().message,
            "rejected setpoint 2 (t = 0.6 s): " + problem + "; keeping the previous setpoint");
  EXPECT_EQ(logic.needed_setpoint_refusal(), std::nullopt) << "no state needs setpoint 2 yet";
  deliver(grant(149, 2));
  deliver(state(1));
  const std::string needed =
      "setpoint 2 was refused: " + problem + "; the run cannot go on without it (state 1 waits for it)";
  EXPECT_EQ(logic.needed_setpoint_refusal(), needed) << "the grant counts setpoint 2: state 1 waits for it";
  EXPECT_NO_THROW(logic.check_the_run()) << "the supervisor's own setpoint may still come";
  std::this_thread::sleep_for(dds::NeededRefusal::kGrace + std::chrono::milliseconds(50));
  EXPECT_EQ(test::thrown<std::runtime_error>([&] { logic.check_the_run(); }),
            "agent 1: " + needed + ": stopping the run")
      << "the refusal stood past the grace";
  deliver(timeline().setpoints[1]);
  EXPECT_EQ(logic.needed_setpoint_refusal(), std::nullopt) << "the real setpoint 2 came after all";
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(logic.done_report(), "done at step 1; 0 states skipped; 1 setpoints rejected");
}

TEST_F(AgentLogicTest, ASetpointRejectedWhileJoiningIsSaidInTheStartingPhase) {
  deliver(timeline().setpoints[0]);
  deliver(timeline().setpoints[0]);
  EXPECT_EQ(transport.reports,
            (std::vector<std::string>{"setpoint 1 rejected at step 0: setpoint number 1 was already received"}));
  ASSERT_EQ(transport.statuses.size(), 1u);
  EXPECT_EQ(transport.statuses[0].phase, dds::Phase::kStarting);
}

TEST_F(AgentLogicTest, TheFinalStateEndsItsPart) {
  fly();
  deliver(grant(200, 3));
  deliver(timeline().setpoints[1]);
  deliver(timeline().setpoints[2]);
  deliver(state(199));
  EXPECT_FALSE(logic.finished());
  EXPECT_EQ(transport.notified, 0);
  deliver(state(200, dds::kStateFinal));
  EXPECT_TRUE(logic.finished());
  EXPECT_EQ(logic.stage(), AgentStage::kFinished);
  EXPECT_EQ(transport.notified, 1) << "the node's thread is woken to finish";
  EXPECT_TRUE(law.calls.back().final);
  EXPECT_EQ(law.calls.back().setpoint, 3u);
  deliver(state(201));
  deliver(assignment(0, 1));
  deliver(assignment(kIncarnation, 2));
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{199, 200})) << "nothing is answered after the final state";
  EXPECT_EQ(logic.answered(), 200);
  EXPECT_TRUE(transport.statuses.empty()) << "a finished agent says nothing more of its vehicle";
  EXPECT_EQ(logic.done_report(), "done at step 200; 0 states skipped; 0 setpoints rejected");
}

TEST_F(AgentLogicTest, StopsWhenThePlantEndsTheRunOrIsGone) {
  transport.hear_plant(dds::Phase::kRunning);
  EXPECT_NO_THROW(logic.check_the_plant());
  transport.hear_plant(dds::Phase::kPaused);
  EXPECT_TRUE(logic.held()) << "a paused plant waits for another vehicle's agent";
  transport.hear_plant(dds::Phase::kStopped, "the bar's tension went negative");
  EXPECT_EQ(test::thrown<std::runtime_error>([&] { logic.check_the_plant(); }),
            "agent 1: the plant ended the run: the bar's tension went negative")
      << "a stopped plant ends the run";
  transport.hear_plant(dds::Phase::kInterrupted);
  EXPECT_EQ(test::thrown<dds::Interrupted>([&] { logic.check_the_plant(); }),
            "agent 1: stopping because the plant was interrupted");
  transport.hear_plant(dds::Phase::kRunning);
  transport.table.update({dds::Role::kPlant, 0, 3, dds::Phase::kRunning, 0, "3@h", ""}, {false, false, 0});
  EXPECT_EQ(test::thrown<std::runtime_error>([&] { logic.check_the_run(); }),
            "agent 1: the plant (3@h) is gone: its liveliness lapsed; stopping")
      << "a lost plant ends the run";
}

TEST_F(RealtimeAgentLogicTest, AnswersOnlyTheNewestState) {
  deliver(assignment(kIncarnation, 1));
  deliver(state(0));
  deliver(state(1));
  deliver(state(2));
  logic.start_answering();
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{2})) << "realtime: the states it missed are dropped";
  deliver(state(5));
  EXPECT_EQ(transport.steps(), (std::vector<std::int64_t>{2, 5})) << "no grant is waited for";
  EXPECT_EQ(logic.done_report(), "done at step 5; 2 states skipped; 0 setpoints rejected");
}

TEST_F(RealtimeAgentLogicTest, ARefusedSetpointIsNeededOnceItsStepIsAnswered) {
  deliver(assignment(kIncarnation, 1));
  logic.start_answering();
  deliver(timeline().setpoints[0]);
  SetpointEvent stray = timeline().setpoints[1];
  stray.sequence = 4;
  deliver(stray);
  deliver(state(49));
  EXPECT_EQ(logic.needed_setpoint_refusal(), std::nullopt) << "a number outside the run is never needed";
  SetpointEvent moved = timeline().setpoints[1];
  moved.time = 0.6;
  deliver(moved);
  EXPECT_EQ(logic.needed_setpoint_refusal(), std::nullopt) << "state 49 needs only setpoint 1";
  deliver(state(50));
  EXPECT_EQ(logic.needed_setpoint_refusal(),
            "setpoint 2 was refused: it differs from this process's scenario: time 0.6 s instead of 0.5 s; the run "
            "cannot go on without it (state 50 waits for it)");
  EXPECT_EQ(law.calls.back().setpoint, 1u) << "it keeps the previous setpoint";
}

/// Keeps every state it is given.
class StateLaw final : public Law {
 public:
  Command update(const State& state, const Setpoint&, const Vehicle&) override {
    states.push_back(state);
    Command c;
    c.thrust = {0.0, 0.0, 10.0};
    return c;
  }
  std::vector<State> states;
};

TEST(AgentLogicSensing, TheLawIsGivenTheVehiclesMeasurementAndTheCommandCarriesIt) {
  std::ifstream in(BARSIM_SOURCE_DIR "/tests/unit/support/timeline.toml");
  std::stringstream text;
  text << in.rdbuf();
  const Scenario sensed = parse_scenario(
      text.str() + "\n[sensing]\nlatency = 0.02\nposition_noise = 0.01\nestimator = \"finite_difference\"\n",
      "timeline.toml");
  const Vehicle vehicle = vehicle_of(sensed, 0, "timeline.toml");
  StateLaw law;
  FakeTransport transport;
  AgentLogic logic(sensed, dds::ClockMode::kLockstep, kIncarnation, law, vehicle, transport);
  logic.on_assignment(assignment(kIncarnation, 1));
  logic.start_answering();
  logic.on_setpoint(sensed.setpoints[0]);
  logic.on_grant(grant(49, 1));
  VehicleSensor reference(sensed.simulation.sensing[0], 0, sensed.simulation.seed, 0.01);
  for (std::int64_t k = 0; k < 6; ++k) {
    dds::PlantSample s = state(k);
    s.x.n() = kE1;
    s.x.p_vehicle(0) = Vector3(0.1 * static_cast<double>(k), 0.0, 1.0);
    s.x.p_vehicle(1) = Vector3(-0.1 * static_cast<double>(k), 0.0, 1.0);
    if (k > 0) s.held[0].step = k - 1;
    logic.on_state(s);
    logic.advance();
    const MechanicalState& expected = reference.measure(s.x, k);
    ASSERT_EQ(law.states.size(), static_cast<size_t>(k + 1));
    EXPECT_EQ(law.states.back().p_vehicle[0], vector_of(expected.p_vehicle(0))) << k;
    EXPECT_NE(law.states.back().p_vehicle[0], vector_of(s.x.p_vehicle(0))) << "not the truth: " << k;
    EXPECT_EQ(law.states.back().v_vehicle[0], vector_of(expected.v_vehicle(0))) << k;
    EXPECT_EQ(law.states.back().p_vehicle[1], vector_of(s.x.p_vehicle(1))) << "the other vehicle's is not sensed";
    const Measurement& m = transport.commands.back().command.measured;
    EXPECT_EQ(m.p_vehicle, expected.p_vehicle(0)) << k;
    EXPECT_EQ(m.v_vehicle, expected.v_vehicle(0)) << k;
    EXPECT_EQ(m.n, expected.n()) << k;
    ASSERT_EQ(transport.measurements.size(), static_cast<size_t>(k + 1));
    EXPECT_EQ(transport.measurements.back().vehicle_id, 1);
    EXPECT_EQ(transport.measurements.back().step, k);
    EXPECT_EQ(transport.measurements.back().measured.p_vehicle, m.p_vehicle) << "barsim/measurement/1 is the command's";
  }
}

}  // namespace
}  // namespace barsim::bridge
