// The stability verdict over a timeline (analyze, sim and run share it): one
// row per setpoint, the first unstable one named, the invariance of the
// closed loop under translations and yaw (companion Remark 13), the modes'
// damping and what moves, and advice that, followed, fixes the file.
#include "core/study/timeline_stability.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace barsim {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

std::filesystem::path data(const std::string& name) {
  return std::filesystem::path(BARSIM_SOURCE_DIR) / "tests" / "data" / name;
}

std::string text_of(const std::string& name) {
  std::ifstream in(data(name));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The file with each (from, to) replaced, every occurrence.
Scenario edited(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string t = text_of(name);
  for (const auto& [from, to] : edits) {
    for (auto at = t.find(from); at != std::string::npos; at = t.find(from, at + to.size())) {
      t.replace(at, from.size(), to);
    }
  }
  return parse_scenario(t, name);
}

TEST(TimelineStability, AStableFileIsStableAtEverySetpoint) {
  const TimelineStability t = analyze_timeline(load_scenario(data("stable.toml")));
  ASSERT_EQ(t.setpoints.size(), 4u);
  for (const SetpointStability& s : t.setpoints) EXPECT_EQ(s.verdict(), "stable") << s.sequence;
  EXPECT_TRUE(t.stable());
  EXPECT_EQ(t.verdict(), "stable at all 4 setpoints");
  EXPECT_TRUE(t.warnings().empty());
  EXPECT_EQ(t.setpoints[3].label, "tilt");
  EXPECT_DOUBLE_EQ(t.setpoints[3].equilibrium.setpoint.pitch, 20.0 * std::numbers::pi / 180.0);
}

TEST(TimelineStability, NamesTheFirstUnstableSetpointWithItsSlowestEigenvalue) {
  const TimelineStability t = analyze_timeline(load_scenario(data("unstable-later.toml")));
  ASSERT_EQ(t.setpoints.size(), 4u);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(t.setpoints[k].stable()) << k + 1;
  const SetpointStability& tilt = t.setpoints[3];
  EXPECT_FALSE(tilt.stable());
  EXPECT_EQ(tilt.verdict(), "unstable");
  EXPECT_GT(tilt.slowest().eigenvalue.real(), 0.0);
  EXPECT_DOUBLE_EQ(tilt.slowest().eigenvalue.real(), tilt.equilibrium.max_real_part);
  EXPECT_DOUBLE_EQ(t.max_real_part(), tilt.equilibrium.max_real_part);
  EXPECT_EQ(t.unstable_setpoints(), std::vector<std::uint32_t>{4});
  EXPECT_FALSE(t.stable());
  EXPECT_EQ(t.verdict(), "unstable at setpoint 4 (\"tilt\"): eigenvalue " + eigenvalue_text(tilt.slowest().eigenvalue));
  EXPECT_THAT(t.verdict(), StartsWith("unstable at setpoint 4 (\"tilt\"): eigenvalue +1.19"));
}

TEST(TimelineStability, LevelSetpointsShareThePapersEquilibriumWhereverTheyAre) {
  // Companion Remark 13: the closed loop is invariant under translations and
  // rotations about e3, so a level setpoint anywhere, at any yaw, has the
  // eigenvalues of the canonical equilibrium.
  const TimelineStability t = analyze_timeline(load_scenario(data("stable.toml")));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(t.setpoints[k].equilibrium.max_real_part, t.report.max_real_part, 1e-9) << k + 1;
  }
  const Scenario s = load_scenario(data("stable.toml"));
  const EquilibriumStability turned = analyze_equilibrium(s.model, s.control.vehicles, s.setpoints[2].setpoint, 10.0);
  EXPECT_NEAR(turned.max_real_part, t.report.max_real_part, 1e-9) << "analysed at its own yaw, not shared";
}

TEST(TimelineStability, NarrowsToOneSetpoint) {
  const TimelineStability t = analyze_timeline(load_scenario(data("unstable-later.toml")), 2);
  ASSERT_EQ(t.setpoints.size(), 1u);
  EXPECT_EQ(t.setpoints[0].sequence, 2u);
  EXPECT_EQ(t.verdict(), "stable at setpoint 2");
  EXPECT_EQ(analyze_timeline(load_scenario(data("negative-gain.toml")), 1).verdict(),
            analyze_timeline(load_scenario(data("negative-gain.toml"))).verdict());
}

TEST(ClosedLoopModes, DampingRatioAndPeriodAreThoseOfTheEigenvalue) {
  const TimelineStability t = analyze_timeline(load_scenario(data("stable.toml")));
  const std::vector<ClosedLoopMode>& modes = t.setpoints[0].equilibrium.modes;
  // One mode per real eigenvalue and per conjugate pair.
  std::size_t counted = 0;
  for (const ClosedLoopMode& m : modes) {
    counted += m.period ? 2 : 1;
    EXPECT_NEAR(m.damping_ratio, -m.eigenvalue.real() / std::abs(m.eigenvalue), 1e-15);
    if (m.period) {
      EXPECT_NEAR(*m.period * m.eigenvalue.imag(), 2.0 * std::numbers::pi, 1e-12);
    }
    EXPECT_FALSE(m.motion.empty());
  }
  EXPECT_EQ(counted, t.setpoints[0].equilibrium.jacobian_eigenvalues.size());
  EXPECT_EQ(&t.setpoints[0].slowest(), &modes.back());
}

/// The motion closed_loop_modes names for the mode with this eigenvalue.
std::string motion_of(const std::vector<ClosedLoopMode>& modes, std::complex<double> eigenvalue) {
  const auto near = std::min_element(modes.begin(), modes.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.eigenvalue - eigenvalue) < std::abs(b.eigenvalue - eigenvalue);
  });
  return near->motion;
}

TEST(ClosedLoopModes, NameTheMotionOfTheTheoremsBlocks) {
  // With designed gains the motions decouple (Theorem 29): the eigenvalues of
  // the vertical block A_z belong to modes that move the bar up and down, those
  // of the yaw block A_psi to modes that yaw it. (The lateral block's y is a
  // weighted mix of sideways motion and yaw when the vehicles differ, so it
  // has no one name.)
  const TimelineStability t = analyze_timeline(load_scenario(data("stable.toml")));
  ASSERT_TRUE(t.report.theorem_blocks);
  const std::vector<ClosedLoopMode>& modes = t.setpoints[0].equilibrium.modes;
  for (const auto& e : t.report.block_eigenvalues[static_cast<size_t>(Motion::kZ)]) {
    if (e.imag() >= 0.0) {
      EXPECT_THAT(motion_of(modes, e), StartsWith("bar up and down")) << e;
    }
  }
  for (const auto& e : t.report.block_eigenvalues[static_cast<size_t>(Motion::kPsi)]) {
    if (e.imag() >= 0.0) {
      EXPECT_THAT(motion_of(modes, e), HasSubstr("yaw")) << e;
    }
  }
}

TEST(TimelineStability, WarnsOncePerPoorlyDampedModeNamingEverySetpointThatHasIt) {
  const TimelineStability t =
      analyze_timeline(edited("stable.toml", {{"kd_x = 3.5", "kd_x = 2.5"}, {"kd_y = 3.5", "kd_y = 2.5"}}));
  EXPECT_TRUE(t.stable());
  for (const SetpointStability& s : t.setpoints) EXPECT_EQ(s.verdict(), "poorly damped") << s.sequence;
  EXPECT_EQ(t.verdict(), "stable at all 4 setpoints, poorly damped at 4 of them (see the warnings)");
  ASSERT_FALSE(t.warnings().empty());
  EXPECT_THAT(t.warnings()[0],
              StartsWith("setpoint 1 (\"hover\"), 2 and 3: a poorly damped mode, cables swinging in yaw with "
                         "bar yaw: damping ratio 0.0978 (below 0.1), period 1.9 s"));
  for (const std::string& w : t.warnings()) EXPECT_THAT(w, HasSubstr("damping ratio 0.0")) << w;
}

/// The check of the condition whose name starts with `name`.
const ConditionCheck& check_of(const TimelineStability& t, const std::string& name) {
  for (const ConditionCheck& c : t.conditions) {
    if (c.condition.name.starts_with(name)) return c;
  }
  throw std::runtime_error("no condition " + name);
}

TEST(ConditionAdvice, SaysWhichKeyToMoveWhichWayAndPastWhatBound) {
  const TimelineStability t = analyze_timeline(load_scenario(data("negative-gain.toml")));
  EXPECT_EQ(check_of(t, "k_r > kp_x/kd_x").advice,
            "k_r is 6, companion (88) needs it above 10: raise k_r above 10, or lower kp_x, or raise kd_x");
  EXPECT_EQ(check_of(t, "kd_x > -f_p,x/k_r").advice,
            "kd_x of vehicle 2 is -0.04862: raise kd_x above 0.09862, or raise k_r");
  EXPECT_EQ(check_of(t, "kp_x > -f_p,x").advice, "kp_x of vehicle 2 is -0.09173: raise kp_x above 0.5917");
  EXPECT_EQ(check_of(t, "kd_x > -f_p,x/k_r").keys, "[control] kd_x, k_r");
  EXPECT_EQ(check_of(t, "k_r > kp_y/kd_y").advice, "") << "it holds";
  EXPECT_EQ(check_of(t, "T_i* > 0").keys, "[[timeline.setpoint]] pitch_deg, normal_force");
}

TEST(ConditionAdvice, EachWayItNamesWidensTheMargin) {
  // "or raise k_r": raising k_r alone makes vehicle 2's designed kd_x larger.
  const double kd_x_2 = load_scenario(data("negative-gain.toml")).control.vehicles[1].gains.kd_x;
  EXPECT_GT(edited("negative-gain.toml", {{"k_r = 6.0", "k_r = 8.0"}}).control.vehicles[1].gains.kd_x, kd_x_2);
  // Following the advice past the bounds fixes every condition, and the file.
  const TimelineStability fixed =
      analyze_timeline(edited("negative-gain.toml", {{"kd_x = 0.05", "kd_x = 0.5"}, {"kp_x = 0.5", "kp_x = 1.0"}}));
  for (const ConditionCheck& c : fixed.conditions) EXPECT_TRUE(c.condition.holds) << c.condition.name;
  EXPECT_TRUE(fixed.stable()) << fixed.verdict();
}

}  // namespace
}  // namespace barsim
