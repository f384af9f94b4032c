#include "core/run/run_recorder.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/run/closed_loop.hpp"

namespace barsim {
namespace {

constexpr const char* kScenario = R"(
[world.bar]
mass = 1.0
inertia = 0.5
[[world.vehicle]]
id = 1
mass = 2.0
cable_length = 1.0
attachment = 0.8
[[world.vehicle]]
id = 2
mass = 2.5
cable_length = 1.2
attachment = -0.8
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = 4.0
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
  const nlohmann::json summary = recorder.finish("completed", {{"mode", "test"}});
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
  for (const std::string status : {"completed", "failed: the plant is gone"}) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::create_symlink("/dev/full", dir / "trajectory.csv");
    RunRecorder recorder(s, dir);
    ClosedLoopSimulation(s).run([&](const StepRecord& r) { recorder.add(r); });
    if (status == "completed") {
      EXPECT_THROW(recorder.finish(status, nlohmann::json::object()), std::runtime_error);
    } else {
      recorder.finish(status, nlohmann::json::object());
    }
    std::ifstream in(dir / "summary.json");
    const nlohmann::json read = nlohmann::json::parse(in);
    EXPECT_EQ(read["status"], status == "completed" ? "failed: cannot write " + (dir / "trajectory.csv").string() +
                                                          ": No space left on device"
                                                    : status);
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
  const nlohmann::json summary = recorder.finish("completed", nlohmann::json::object());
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

}  // namespace
}  // namespace barsim
