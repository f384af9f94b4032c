#include "core/run/trajectory_csv.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace barsim {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

StepRecord random_record(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 10.0);
  StepRecord r;
  r.step = 1234;
  r.t = 12.34;
  for (Eigen::Index k = 0; k < 24; ++k) r.x.x(k) = n(rng) / 3.0;
  for (VehicleCommand& c : r.command) {
    c.u = Vector3(n(rng), n(rng), n(rng));
    c.thrust = Vector3(n(rng), n(rng), n(rng));
    c.r = Vector3(n(rng), n(rng), n(rng)).normalized();
    c.xi = n(rng) / 7.0;
    c.saturated = 5;
  }
  r.tension = {n(rng), n(rng)};
  r.residual = 1.5e-16;
  r.cables.taut = {true, false};
  r.cables.impulse = {0.0, n(rng)};
  return r;
}

TEST(TrajectoryCsv, HeaderNamesEveryColumnOnce) {
  std::string header = TrajectoryCsvWriter::header();
  ASSERT_EQ(header.back(), '\n');
  header.pop_back();
  const auto names = split(header);
  EXPECT_EQ(names.size(), 1u + 32u + 2u + 12u + 4u + 4u);
  EXPECT_EQ(names.front(), "t");
  EXPECT_EQ(names[1], "p_x");
  EXPECT_EQ(names[32], "xi2");
  EXPECT_EQ(names[33], "T1");
  EXPECT_EQ(names[35], "u1_x");
  EXPECT_EQ(names[38], "thrust1_x");
  EXPECT_EQ(names[50], "step");
  // The cables' columns come last, so that every column before keeps its place.
  EXPECT_EQ(std::vector<std::string>(names.begin() + 51, names.end()),
            (std::vector<std::string>{"taut1", "taut2", "impulse1", "impulse2"}));
  std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
}

TEST(TrajectoryCsv, MeasuredColumnsComeLastAndOnlyWhenAsked) {
  std::mt19937 rng(173);
  StepRecord r = random_record(rng);
  for (size_t j = 0; j < r.command.size(); ++j) {
    const double s = static_cast<double>(j + 1);
    r.command[j].measured =
        Measurement{Vector3(0.1, 0.2, 0.3) * s, Vector3(1.5, -2.5, 3.5) * s, Vector3(0.6, 0.8, 0.0), -0.125 * s};
  }
  const std::string plain = TrajectoryCsvWriter::header();
  std::string header = TrajectoryCsvWriter::header(true);
  ASSERT_EQ(header.substr(0, plain.size() - 1), plain.substr(0, plain.size() - 1)) << "every column keeps its place";
  header.pop_back();
  const auto names = split(header);
  ASSERT_EQ(names.size(), 55u + 20u);
  EXPECT_EQ(std::vector<std::string>(names.begin() + 55, names.begin() + 65),
            (std::vector<std::string>{"meas1_px", "meas1_py", "meas1_pz", "meas1_vx", "meas1_vy", "meas1_vz",
                                      "meas1_nx", "meas1_ny", "meas1_nz", "meas1_wz"}));
  EXPECT_EQ(names.back(), "meas2_wz");

  const std::string row = TrajectoryCsvWriter::row(r);
  std::string measured = TrajectoryCsvWriter::row(r, true);
  EXPECT_EQ(measured.substr(0, row.size() - 1), row.substr(0, row.size() - 1));
  measured.pop_back();
  const auto cells = split(measured);
  ASSERT_EQ(cells.size(), 75u);
  EXPECT_EQ(std::vector<std::string>(cells.begin() + 65, cells.end()),
            (std::vector<std::string>{"0.2", "0.4", "0.6", "3", "-5", "7", "0.6", "0.8", "0", "-0.25"}));
}

TEST(TrajectoryCsv, RowsReadBackToTheSameBits) {
  std::mt19937 rng(171);
  const StepRecord r = random_record(rng);
  std::string line = TrajectoryCsvWriter::row(r);
  line.pop_back();
  const auto cells = split(line);
  ASSERT_EQ(cells.size(), 55u);
  EXPECT_EQ(std::strtod(cells[0].c_str(), nullptr), r.t);
  for (int k = 0; k < 24; ++k) EXPECT_EQ(std::strtod(cells[1 + k].c_str(), nullptr), r.x.x(k)) << k;
  EXPECT_EQ(std::strtod(cells[25].c_str(), nullptr), r.command[0].r(0));
  EXPECT_EQ(std::strtod(cells[31].c_str(), nullptr), r.command[0].xi);
  EXPECT_EQ(std::strtod(cells[34].c_str(), nullptr), r.tension[1]);
  EXPECT_EQ(std::strtod(cells[44].c_str(), nullptr), r.command[1].thrust(0));
  EXPECT_EQ(cells[48], "5");
  EXPECT_EQ(cells[50], "1234");
  EXPECT_EQ(cells[51], "1");
  EXPECT_EQ(cells[52], "0");
  EXPECT_EQ(cells[53], "0");
  EXPECT_EQ(std::strtod(cells[54].c_str(), nullptr), r.cables.impulse[1]);
}

TEST(TrajectoryCsv, RowsHaveFmtsShortestRoundTripText) {
  // The text of every number is fmt's "{}" (so files stay byte-comparable
  // across versions), also at the edges of its fixed/exponent choice.
  StepRecord r;
  r.step = 7;
  r.t = 0.07;
  const double edges[] = {1e-5,
                          1e-4,
                          0.1,
                          -0.0,
                          1e15,
                          1e16,
                          123456789012345678.0,
                          5e-324,
                          2.2250738585072014e-308,
                          -1.5,
                          1.0 / 3.0,
                          1e300,
                          42.0,
                          0.30000000000000004};
  for (Eigen::Index k = 0; k < 24; ++k)
    r.x.x(k) = edges[static_cast<size_t>(k) % std::size(edges)] * static_cast<double>(k + 1);
  r.command[0].xi = edges[0];
  r.command[1].u = Vector3(edges[1], edges[2], edges[3]);
  r.residual = edges[7];
  r.cables.taut = {false, true};
  r.cables.impulse = {edges[3], edges[12]};
  std::string expected = fmt::format("{}", r.t);
  for (Eigen::Index k = 0; k < 24; ++k) expected += fmt::format(",{}", r.x.x(k));
  const auto vec = [](const Vector3& v) { return fmt::format(",{},{},{}", v(0), v(1), v(2)); };
  expected += vec(r.command[0].r) + vec(r.command[1].r);
  expected += fmt::format(",{},{},{},{}", r.command[0].xi, r.command[1].xi, r.tension[0], r.tension[1]);
  for (const VehicleCommand& c : r.command) expected += vec(c.u) + vec(c.thrust);
  expected += fmt::format(",{},{},{},{}", r.residual, r.command[0].saturated, r.command[1].saturated, r.step);
  expected += fmt::format(",0,1,{},{}\n", r.cables.impulse[0], r.cables.impulse[1]);
  EXPECT_EQ(TrajectoryCsvWriter::row(r), expected);
}

TEST(TrajectoryCsv, WritesTheHeaderAndRowsToTheFile) {
  std::mt19937 rng(172);
  const auto path = std::filesystem::temp_directory_path() / "barsim_test_trajectory.csv";
  {
    TrajectoryCsvWriter w(path);
    w.write(random_record(rng));
    w.write(random_record(rng));
    EXPECT_EQ(w.rows(), 2);
  }
  std::ifstream in(path);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 3);
  std::filesystem::remove(path);
  EXPECT_THROW(TrajectoryCsvWriter("/nonexistent-dir/x.csv"), std::runtime_error);
}

// Rows reach the file in writes of up to 1 MiB, not stdio's default 4 KiB
// (glibc ignores setvbuf's size unless it is given the buffer).
TEST(TrajectoryCsv, BuffersAboutAMebibyteOfRowsBeforeWriting) {
  std::mt19937 rng(173);
  const auto path = std::filesystem::temp_directory_path() / "barsim_test_trajectory_buffer.csv";
  TrajectoryCsvWriter w(path);
  std::size_t bytes = TrajectoryCsvWriter::header().size();
  while (bytes < 512 * 1024) {
    const StepRecord r = random_record(rng);
    bytes += TrajectoryCsvWriter::row(r).size();
    w.write(r);
  }
  EXPECT_EQ(std::filesystem::file_size(path), 0u) << "rows written before the buffer was full";
  w.flush();
  EXPECT_EQ(std::filesystem::file_size(path), bytes);
  std::filesystem::remove(path);
}

// A full disk (/dev/full: every write fails with ENOSPC) is an error the
// moment rows fail to reach the file, naming the file and the reason: the
// recorder must not confirm rows it could not keep.
TEST(TrajectoryCsv, AFlushThatCannotWriteThrowsNamingTheFile) {
  std::mt19937 rng(174);
  TrajectoryCsvWriter w("/dev/full");
  w.write(random_record(rng));
  try {
    w.flush();
    FAIL() << "a flush to /dev/full did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("cannot write /dev/full: No space left on device"));
  }
}

TEST(TrajectoryCsv, ARowCanCarryTheImpulsesOfTheStepsSinceTheLastRow) {
  std::mt19937 rng(175);
  const StepRecord r = random_record(rng);
  fmt::memory_buffer out;
  TrajectoryCsvWriter::append_row(out, r, {0.25, 1.5});
  // The same row but for its impulse columns.
  const std::string own = TrajectoryCsvWriter::row(r);
  const std::string own_impulses = fmt::format(",{},{}\n", r.cables.impulse[0], r.cables.impulse[1]);
  ASSERT_TRUE(own.ends_with(",1,0" + own_impulses)) << own;
  EXPECT_EQ(fmt::to_string(out), own.substr(0, own.size() - own_impulses.size()) + ",0.25,1.5\n");
}

TEST(TrajectoryCsv, RecordsEveryNthAndTheLastStep) {
  EXPECT_TRUE(is_recorded_step(0, 100, 7));
  EXPECT_TRUE(is_recorded_step(14, 100, 7));
  EXPECT_FALSE(is_recorded_step(15, 100, 7));
  EXPECT_TRUE(is_recorded_step(100, 100, 7));
}

}  // namespace
}  // namespace barsim
