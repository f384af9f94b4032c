#include "core/sim/run_recorder.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/sim/closed_loop.hpp"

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
)";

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

}  // namespace
}  // namespace barsim
