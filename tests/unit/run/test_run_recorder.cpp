#include "core/run/run_recorder.hpp"
#include "tests/unit/support/small_scenario.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "core/run/closed_loop.hpp"

namespace barsim {
namespace {

const std::string kScenario = test::small_world_and_gains() + R"(
[simulation]
duration = 1.0
record_every = 7
[[timeline.setpoint]]
time = 0.0
position = [0.0, 0.0, 1.0]
[[timeline.disturbance]]
time = 0.505
duration = 0.1
target = "vehicle2"
force = [0.0, 3.0, 0.0]
label = "kick"
)";

std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    bool quoted = false;
    std::string field;
    for (char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    out.push_back(fields);
  }
  return out;
}

int count_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(RunRecorder, WritesTheRunDirectory) {
  const Scenario s = parse_scenario(kScenario, "r.toml");
  const auto dir = std::filesystem::temp_directory_path() / "barsim_test_run_recorder";
  std::filesystem::remove_all(dir);
  RunRecorder recorder(s, dir / "nested");
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { recorder.add(r); });
  const nlohmann::json summary = recorder.finish(RunOutcome::completed(), {{"mode", "test"}});
  // Steps 0, 7, ..., 98 and the last step 100.
  EXPECT_EQ(recorder.rows(), 16);
  EXPECT_EQ(count_lines(dir / "nested" / "trajectory.csv"), 17);
  std::ifstream in(dir / "nested" / "summary.json");
  const nlohmann::json read = nlohmann::json::parse(in);
  EXPECT_EQ(read, summary);
  EXPECT_EQ(read["mode"], "test");
  EXPECT_EQ(read["rows"], 16);
  EXPECT_EQ(read["steps"], 100);
  EXPECT_FALSE(std::filesystem::exists(dir / "nested" / "summary.json.tmp"));
  std::filesystem::remove_all(dir);
}

// trajectory.csv on a full disk (a link to /dev/full): the rows are lost, so
// the run is not a success, and the summary still says why.
TEST(RunRecorder, RowsThatCannotBeWrittenFailTheRunAndTheSummarySaysSo) {
  const Scenario s = parse_scenario(kScenario, "r.toml");
  const auto dir = std::filesystem::temp_directory_path() / "barsim_test_run_recorder_full";
  const RunOutcome plant_gone = RunOutcome::failed("plant", "the plant is gone");
  for (const RunOutcome& given : {RunOutcome::completed(), plant_gone}) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::create_symlink("/dev/full", dir / "trajectory.csv");
    RunRecorder recorder(s, dir);
    ClosedLoopSimulation(s).run([&](const StepRecord& r) { recorder.add(r); });
    if (given.status == RunStatus::kCompleted) {
      EXPECT_THROW(recorder.finish(given, nlohmann::json::object()), std::runtime_error);
    } else {
      recorder.finish(given, nlohmann::json::object());
    }
    std::ifstream in(dir / "summary.json");
    const RunOutcome read = outcome_from_json(nlohmann::json::parse(in));
    EXPECT_EQ(read.status, RunStatus::kFailed);
    // The run's own failure stays; a completed one fails on the rows it lost, by no process.
    EXPECT_EQ(read.failed_process, given.failed_process);
    EXPECT_EQ(read.reason, given.status == RunStatus::kCompleted
                               ? "cannot write " + (dir / "trajectory.csv").string() + ": No space left on device"
                               : given.reason);
  }
  std::filesystem::remove_all(dir);
}

TEST(RunRecorder, EventsSayWhoAppliedAndRefusedWhatAndTheScenarioIsKept) {
  const auto dir = std::filesystem::temp_directory_path() / "barsim_test_run_recorder_events";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "source.toml";
  std::ofstream(file) << kScenario;
  const Scenario s = load_scenario(file);
  RunRecorder recorder(s, dir / "run");
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { recorder.add(r); }, {},
                              [&](const AppliedEvent& e) { recorder.add_applied(e); });
  recorder.add_rejected(RejectedSample{"setpoint", 3, 12, "agent 2", "77@h", "setpoint number 3 is not in this run"});
  const nlohmann::json summary = recorder.finish(RunOutcome::completed(), nlohmann::json::object());
  EXPECT_EQ(load_scenario(dir / "run" / "scenario.toml").model.m_vehicle(1), 2.5) << "the run's own scenario";
  const auto table = csv_rows(dir / "run" / "events.csv");
  ASSERT_EQ(table.size(), 1u + 2 + 3 + 1);  // header, 2 events, 3 applied, 1 rejected
  EXPECT_EQ(table[0].back(), "normal_force");
  for (const auto& row : table) EXPECT_EQ(row.size(), 15u) << row[1];
  std::vector<std::string> kinds;
  for (size_t k = 1; k < table.size(); ++k) kinds.push_back(table[k][1] + "/" + table[k][13] + "/" + table[k][12]);
  EXPECT_EQ(kinds, (std::vector<std::string>{"setpoint/supervisor/0", "applied/agent 1/0", "applied/agent 2/0",
                                             "rejected/agent 2/12", "applied/plant/50", "disturbance/supervisor/50"}))
      << "by time: the step that applies the pulse starts at 0.5 s, the pulse at 0.505 s";
  EXPECT_TRUE(summary["timeline_applied"]);
  EXPECT_EQ(summary["timeline"][1]["applied"][0]["by"], "plant");
  EXPECT_EQ(summary["timeline"][1]["step"], 50) << "the pulse acts from inside step 50";
  EXPECT_EQ(summary["rejected"][0]["reason"], "setpoint number 3 is not in this run");
  std::filesystem::remove_all(dir);
}

/// The closed loop's records with cable 2 slack in steps 24 to 29 and 32,
/// snapping taut in steps 30 and 33.
void add_records_with_slack(const Scenario& s, RunRecorder& recorder) {
  ClosedLoopSimulation(s).run([&](const StepRecord& record) {
    StepRecord r = record;
    CableStep& c = r.cables;
    const auto event = [&](const CableEvent& e) { c.events[static_cast<std::size_t>(c.event_count++)] = e; };
    if (r.step == 24) event({0.2345, 1, CableEventKind::kSlack, 0.0, 0.0, false});
    if (r.step == 30) event({0.3, 1, CableEventKind::kSnap, 0.83, 1.2, true});
    if (r.step == 32) event({0.3111, 1, CableEventKind::kSlack, 0.0, 0.0, false});
    if (r.step == 33) event({0.3222, 1, CableEventKind::kSnap, 0.125, 0.0625, true});
    c.impulse[1] = r.step == 30 ? 0.83 : r.step == 33 ? 0.125 : 0.0;
    c.taut[1] = !((r.step >= 24 && r.step < 30) || r.step == 32);
    recorder.add(r);
  });
}

TEST(RunRecorder, ADecimatedRowSumsTheImpulsesSinceTheRowBeforeAndNoCableEventIsLost) {
  const Scenario s = parse_scenario(kScenario, "r.toml");
  ASSERT_EQ(s.simulation.record_every, 7);
  const auto dir = std::filesystem::temp_directory_path() / "barsim_test_run_recorder_cables";
  std::filesystem::remove_all(dir);
  RunRecorder recorder(s, dir);
  add_records_with_slack(s, recorder);
  const nlohmann::json summary = recorder.finish(RunOutcome::completed(), nlohmann::json::object());
  const auto rows = csv_rows(dir / "trajectory.csv");
  ASSERT_EQ(rows[0].size(), 55u);
  EXPECT_EQ(rows[0][51], "taut1");
  EXPECT_EQ(rows[0][54], "impulse2");
  const auto row_of = [&](const std::string& step) {
    for (const auto& row : rows) {
      if (row[50] == step) return std::vector<std::string>(row.begin() + 51, row.end());
    }
    return std::vector<std::string>{};
  };
  EXPECT_EQ(row_of("28"), (std::vector<std::string>{"1", "0", "0", "0"})) << "slack at its time";
  // Steps 29 to 35 delivered 0.83 (step 30) and 0.125 (step 33) N s.
  EXPECT_EQ(row_of("35"), (std::vector<std::string>{"1", "1", "0", fmt::format("{}", 0.0 + 0.83 + 0.125)}));
  EXPECT_EQ(row_of("42"), (std::vector<std::string>{"1", "1", "0", "0"}));

  // Every event, though its step has no row.
  std::vector<std::vector<std::string>> cable_rows;
  for (const auto& row : csv_rows(dir / "events.csv")) {
    if (row[1] == "slack" || row[1] == "snap") cable_rows.push_back(row);
  }
  ASSERT_EQ(cable_rows.size(), 4u);
  for (const auto& row : cable_rows) EXPECT_EQ(row.size(), 15u);
  EXPECT_EQ(cable_rows[0][0], "0.2345");
  EXPECT_EQ(cable_rows[0][3], "cable 2 went slack");
  EXPECT_EQ(cable_rows[0][10], "vehicle2");
  EXPECT_EQ(cable_rows[0][12], "24");
  EXPECT_EQ(cable_rows[0][13], "plant");
  EXPECT_EQ(cable_rows[1][1], "snap");
  EXPECT_EQ(cable_rows[1][3], "cable 2 snapped taut: impulse 0.83 N s, 1.2 J lost");
  EXPECT_EQ(cable_rows[3][0], "0.3222");
  const nlohmann::json& cables = summary["cables"];
  ASSERT_EQ(cables["slack_intervals"].size(), 2u);
  EXPECT_EQ(cables["slack_intervals"][1]["start_s"], 0.3111);
  EXPECT_EQ(cables["snap_count"], 2);
  EXPECT_EQ(cables["energy_lost_J"], 1.2 + 0.0625);
  std::filesystem::remove_all(dir);
}

TEST(RunRecorder, RowsWithoutCableEventsAreTheRowsOfBefore) {
  // Every default CableStep: both taut, no impulse, no event row, an empty `cables`.
  const Scenario s = parse_scenario(kScenario, "r.toml");
  const auto dir = std::filesystem::temp_directory_path() / "barsim_test_run_recorder_taut";
  std::filesystem::remove_all(dir);
  RunRecorder recorder(s, dir);
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { recorder.add(r); });
  const nlohmann::json summary = recorder.finish(RunOutcome::completed(), nlohmann::json::object());
  const auto rows = csv_rows(dir / "trajectory.csv");
  for (auto row = rows.begin() + 1; row != rows.end(); ++row) {
    EXPECT_EQ(std::vector<std::string>(row->begin() + 51, row->end()), (std::vector<std::string>{"1", "1", "0", "0"}));
  }
  EXPECT_EQ(summary["cables"], nlohmann::json::parse(R"({"slack_intervals": [], "slack_intervals_truncated": 0,
      "snaps": [], "snaps_truncated": 0, "slack_time_s": [0.0, 0.0], "slack_count": [0, 0], "snap_count": 0,
      "energy_lost_J": 0.0})"));
  std::filesystem::remove_all(dir);
}

// The outcome's own incidents follow those added, in summary.json and in events.csv.
TEST(RunRecorder, TheOutcomesIncidentsFollowTheAddedOnes) {
  const Scenario s = parse_scenario(kScenario, "r.toml");
  const auto dir = std::filesystem::temp_directory_path() / "barsim_test_run_recorder_outcome";
  std::filesystem::remove_all(dir);
  RunRecorder recorder(s, dir);
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { recorder.add(r); });
  recorder.add_incident(RunIncident{20, 0.2, "lost", 2, 0.3, "vehicle 2's agent was lost"});
  const RunIncident fault{60, 0.6, "fault", 0, 0.0, "cable 1 went slack"};
  RunOutcome stopped = RunOutcome::stopped("cable 1 went slack");
  stopped.incidents.push_back(fault);
  const nlohmann::json summary = recorder.finish(stopped, nlohmann::json::object());
  const RunOutcome read = outcome_from_json(summary);
  EXPECT_EQ(read.status, RunStatus::kStopped);
  ASSERT_EQ(read.incidents.size(), 2u);
  EXPECT_EQ(read.incidents[0].kind, "lost");
  EXPECT_EQ(read.incidents[1].message, "cable 1 went slack");
  std::vector<std::string> kinds;
  for (const auto& row : csv_rows(dir / "events.csv")) kinds.push_back(row[1]);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), "fault"), 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace barsim
