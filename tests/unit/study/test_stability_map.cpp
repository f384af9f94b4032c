// barsim map's pieces: the axes it accepts, the scenario variants it reads
// (every check of the file), its points against the analysis itself, and a
// known unstable region (companion (88): k_r below kp_x / kd_x).
#include "core/study/stability_map.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/analysis/stability_report.hpp"
#include "tests/unit/support/scenario_errors.hpp"

namespace barsim {
namespace {

using testing::HasSubstr;

std::filesystem::path quick() {
  return std::filesystem::path(BARSIM_SOURCE_DIR) / "tests" / "integration" / "scenarios" / "quick.toml";
}

using test::scenario_error_of;

TEST(MapAxis, ReadsKeyRangeAndCount) {
  const MapAxis a = parse_map_axis("world.vehicle[2].mass=1:4:7");
  EXPECT_EQ(a.key, "world.vehicle[2].mass");
  EXPECT_EQ(a.n, 7);
  EXPECT_EQ(a.value(0), 1.0);
  EXPECT_EQ(a.value(6), 4.0);
  EXPECT_DOUBLE_EQ(a.value(3), 2.5);
}

TEST(MapAxis, RefusesWhatIsNotAGrid) {
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r=1:4:1"); }),
              HasSubstr("expected N an integer from 2"));
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r=4:1:5"); }), HasSubstr("expected LO < HI"));
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r=1:1:5"); }), HasSubstr("expected LO < HI"));
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r=1:4"); }), HasSubstr("expected KEY=LO:HI:N"));
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r"); }), HasSubstr("expected KEY=LO:HI:N"));
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r=a:4:5"); }),
              HasSubstr("LO \"a\" is not a finite number"));
  EXPECT_THAT(scenario_error_of([] { parse_map_axis("control.k_r=1:4:2.5"); }), HasSubstr("expected N an integer"));
}

TEST(ScenarioVariation, SetsANumberByKeyWithTheChecksOfTheFile) {
  const ScenarioVariation v(quick());
  EXPECT_EQ(v.value("world.vehicle[2].mass"), 3.53);
  EXPECT_EQ(v.value("control.k_r"), 6.0);
  const Scenario heavier = v.with({{"world.vehicle[2].mass", 4.25}, {"control.k_r", 3.0}});
  EXPECT_EQ(heavier.model.m_vehicle(1), 4.25);
  EXPECT_EQ(heavier.model.m_vehicle(0), 2.22);
  EXPECT_EQ(heavier.control.vehicles[0].gains.k_r, 3.0);
  EXPECT_EQ(v.with({}).model.m_vehicle(1), 3.53) << "each variant starts from the file";
  EXPECT_THAT(scenario_error_of([&] {
                (void)v.with({{"world.vehicle[2].mass", -1.0}});
              }),
              HasSubstr("world.vehicle[1].mass = -1.0 is invalid"));
  EXPECT_THAT(scenario_error_of([&] { (void)v.with({{"control.kp_q", 1.0}}); }), HasSubstr("unknown key control.kp_q"));
  EXPECT_THAT(scenario_error_of([&] {
                (void)v.with({{"world.vehicle[3].mass", 1.0}});
              }),
              HasSubstr("no [[vehicle]] entry with id = 3"));
  EXPECT_EQ(v.value("analysis.lambda"), std::nullopt) << "quick.toml has no [analysis]: the default";
  EXPECT_EQ(v.with({{"analysis.lambda", 5.0}}).analysis_lambda, 5.0);
  EXPECT_THAT(scenario_error_of([&] { (void)v.value("world.vehicle[3].mass"); }),
              HasSubstr("no [[vehicle]] entry with id = 3"));
}

TEST(ScenarioVariation, SetsAnyTomlValueByEitherFormOfKey) {
  const ScenarioVariation v(quick());
  EXPECT_EQ(v.value("world.vehicle.2.mass"), 3.53) << "name.N is name[N]";
  const toml::value<std::string> quadratic("quadratic");
  const toml::value<double> heavy(4.25);
  const Scenario s =
      v.scenario_of(v.table_with({{"world.vehicle.1.drag_model", &quadratic}, {"world.vehicle.2.mass", &heavy}}));
  EXPECT_EQ(s.simulation.drag.vehicle[0].model, DragModel::kQuadratic);
  EXPECT_EQ(s.model.m_vehicle(1), 4.25);
  EXPECT_THAT(scenario_error_of([&] {
                (void)v.scenario_of(v.table_with({{"world.vehicle.1.drag_model", &heavy}}));
              }),
              HasSubstr("drag_model"));
}

TEST(StabilityMap, AnUnknownKeyIsRefusedBeforeAnyPoint) {
  const ScenarioVariation v(quick());
  EXPECT_THAT(scenario_error_of(
                  [&] { StabilityMap(v, parse_map_axis("control.kq=1:2:2"), parse_map_axis("pitch_deg=0:10:2"), 1); }),
              HasSubstr("unknown key control.kq"));
  EXPECT_THAT(scenario_error_of(
                  [&] { StabilityMap(v, parse_map_axis("pitch_deg=0:10:2"), parse_map_axis("pitch_deg=0:5:2"), 1); }),
              HasSubstr("two different keys"));
  EXPECT_THAT(scenario_error_of(
                  [&] { StabilityMap(v, parse_map_axis("pitch_deg=0:10:2"), parse_map_axis("control.k_r=1:5:2"), 2); }),
              HasSubstr("has 1 setpoint(s)"));
}

TEST(StabilityMap, ItsPointsAreTheAnalysisOfThoseScenarios) {
  const ScenarioVariation v(quick());
  const StabilityMap map(v, parse_map_axis("control.k_r=1:8:4"), parse_map_axis("pitch_deg=-20:20:3"), 1);
  const std::vector<MapPoint> points = map.evaluate_all(2);
  ASSERT_EQ(points.size(), 12u);
  for (const MapPoint& p : points) {
    ASSERT_EQ(p.status, "ok") << p.x << ", " << p.y;
    const Scenario s = v.with({{"control.k_r", p.x}});
    PoseSetpoint sp = s.setpoints[0].setpoint;
    sp.pitch = p.y * std::acos(-1.0) / 180.0;
    const EquilibriumStability e = analyze_equilibrium(s.model, s.control.vehicles, sp, s.analysis_lambda);
    EXPECT_EQ(p.hurwitz, e.hurwitz);
    EXPECT_NEAR(p.max_real_part, e.max_real_part, 1e-12);
  }
  EXPECT_EQ(map.own_value(map.x()), 6.0);
  EXPECT_EQ(map.own_value(map.y()), 0.0);
}

TEST(StabilityMap, BelowTheAttitudeGainBoundOf88ItIsUnstable) {
  // quick.toml: kp_x / kd_x = 0.8 and kp_y / kd_y = 0.8; k_r must exceed it.
  const ScenarioVariation v(quick());
  const StabilityMap map(v, parse_map_axis("control.k_r=0.4:1.2:5"), parse_map_axis("control.ki_z=0.1:0.3:2"), 1);
  const auto condition = std::find_if(map.conditions().begin(), map.conditions().end(), [](const std::string& c) {
    return c.find("(88)") != std::string::npos || c.find("kp_x/kd_x") != std::string::npos;
  });
  ASSERT_NE(condition, map.conditions().end()) << testing::PrintToString(map.conditions());
  const std::size_t k = static_cast<std::size_t>(condition - map.conditions().begin());
  for (const MapPoint& p : map.evaluate_all(1)) {
    ASSERT_EQ(p.status, "ok");
    if (p.x < 0.8 - 1e-9) {
      EXPECT_FALSE(p.hurwitz) << "k_r = " << p.x;
      EXPECT_LT(p.margins[k], 0.0) << "k_r = " << p.x;
    }
    if (p.x > 0.8 + 1e-9) {
      EXPECT_GT(p.margins[k], 0.0) << "k_r = " << p.x;
    }
  }
}

TEST(StabilityMap, APointTheCablesCannotHoldSaysSo) {
  const ScenarioVariation v(quick());
  const StabilityMap map(v, parse_map_axis("pitch_deg=30:40:2"), parse_map_axis("normal_force_ratio=-6:-5:2"), 1);
  for (const MapPoint& p : map.evaluate_all(1)) {
    EXPECT_THAT(p.status, HasSubstr("no equilibrium")) << p.x << ", " << p.y;
    EXPECT_THAT(p.status, HasSubstr("companion Remark 6"));
  }
}

}  // namespace
}  // namespace barsim
