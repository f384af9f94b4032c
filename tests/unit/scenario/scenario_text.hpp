// Scenario files as text for the tests of core/scenario: the world and
// gains of the paper's experiment, and how to read one or the message it is
// refused with.
#pragma once

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/control/gain_design.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/control/saturation.hpp"
#include "core/model/constraints.hpp"
#include "core/model/equilibrium.hpp"
#include "core/scenario/scenario.hpp"
#include "core/sim/event_limits.hpp"

namespace barsim::test {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// [world] with the vehicles of the paper's experiment; g is left at its default.
inline std::string world(const std::string& d1 = "1.0", const std::string& d2 = "-1.0") {
  return "[world]\n"
         "\n"
         "[world.bar]\n"
         "mass = 1.48\n"
         "inertia = 1.2933\n"
         "\n"
         "[[world.vehicle]]\n"
         "id = 1\n"
         "mass = 2.22\n"
         "cable_length = 1.45\n"
         "attachment = " +
         d1 +
         "\n"
         "\n"
         "[[world.vehicle]]\n"
         "id = 2\n"
         "mass = 3.53\n"
         "cable_length = 1.2\n"
         "attachment = " +
         d2 +
         "\n"
         "\n";
}

inline const std::string kBaseGains =
    "kp_x = 1.0\n"
    "kd_x = 1.5\n"
    "kp_y = 1.1\n"
    "kd_y = 1.6\n"
    "kp_z = 2.0\n"
    "kd_z = 2.5\n"
    "ki_z = 0.5\n"
    "k_r = 4.0\n";

inline const std::string kControl = "[control]\n" + kBaseGains + "bar_mass_estimate = 0.5\n\n";

/// The minimal valid file: [world], [world.bar], two [[world.vehicle]], [control].
inline std::string minimal() { return world() + kControl; }

/// Explicit per-vehicle gains for both vehicles (vehicle 2 with a mass estimate).
inline const std::string kExplicitVehicles =
    "[[control.vehicle]]\n"
    "id = 1\n"
    "kp_x = 1.0\n"
    "kd_x = 2.0\n"
    "kp_y = 1.1\n"
    "kd_y = 2.1\n"
    "kp_psi = 0.1\n"
    "kd_psi = 0.2\n"
    "kp_z = 2.0\n"
    "kd_z = 3.0\n"
    "ki_z = 0.5\n"
    "k_r = 4.0\n"
    "\n"
    "[[control.vehicle]]\n"
    "id = 2\n"
    "kp_x = 1.5\n"
    "kd_x = 2.5\n"
    "kp_y = 1.6\n"
    "kd_y = 2.6\n"
    "kp_psi = -0.3\n"
    "kd_psi = -0.4\n"
    "kp_z = 2.5\n"
    "kd_z = 3.5\n"
    "ki_z = 0.6\n"
    "k_r = 5.0\n"
    "mass_estimate = 3.0\n"
    "\n";

/// 1-based line of the n-th occurrence of needle in text (0 if absent).
inline int line_of(const std::string& text, const std::string& needle, int occurrence = 1) {
  size_t pos = std::string::npos;
  size_t from = 0;
  for (int k = 0; k < occurrence; ++k) {
    pos = text.find(needle, from);
    if (pos == std::string::npos) return 0;
    from = pos + 1;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

inline std::string at(const std::string& text, const std::string& needle, int occurrence = 1) {
  return "test.toml:" + std::to_string(line_of(text, needle, occurrence)) + ": ";
}

inline Scenario parse(const std::string& text) { return parse_scenario(text, "test.toml"); }

/// The message of the ScenarioError that parsing text throws ("" if none).
inline std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError for:\n" << text;
  return "";
}

/// Replaces the first occurrence of from (which must exist) by to.
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

inline std::filesystem::path scenarios_dir() {
#ifdef BARSIM_SOURCE_DIR
  return std::filesystem::path(BARSIM_SOURCE_DIR) / "scenarios";
#else
  // tests/unit/scenario/scenario_text.hpp -> the repository root
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "scenarios";
#endif
}

inline void expect_gains_eq(const VehicleGains& a, const VehicleGains& b) {
  EXPECT_EQ(a.kp_x, b.kp_x);
  EXPECT_EQ(a.kd_x, b.kd_x);
  EXPECT_EQ(a.kp_y, b.kp_y);
  EXPECT_EQ(a.kd_y, b.kd_y);
  EXPECT_EQ(a.kp_psi, b.kp_psi);
  EXPECT_EQ(a.kd_psi, b.kd_psi);
  EXPECT_EQ(a.kp_z, b.kp_z);
  EXPECT_EQ(a.kd_z, b.kd_z);
  EXPECT_EQ(a.ki_z, b.ki_z);
  EXPECT_EQ(a.k_r, b.k_r);
}

inline void expect_unsaturated(const SaturationLimits& s) {
  for (double sigma :
       {s.position_x, s.velocity_x, s.position_y, s.velocity_y, s.position_z, s.velocity_z, s.yaw_rate, s.integral}) {
    EXPECT_TRUE(std::isinf(sigma) && sigma > 0.0);
  }
}

inline void expect_near(const Vector3& a, const Vector3& b, double tol) {
  EXPECT_LT((a - b).norm(), tol) << "a = " << a.transpose() << ", b = " << b.transpose();
}

}  // namespace barsim::test
