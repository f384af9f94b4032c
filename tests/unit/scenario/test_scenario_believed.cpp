// Unit tests for [control.believed]: the model the controllers are designed
// for and run on, while the plant keeps the world's.
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

const std::string kBelief =
    "[control.believed]\n"
    "bar_mass = 1.3\n"
    "bar_inertia = 1.1\n"
    "\n"
    "[[control.believed.vehicle]]\n"
    "id = 2\n"
    "mass = 3.4\n"
    "cable_length = 1.15\n"
    "attachment = -0.95\n";

TEST(ParseScenario, BelievedIsTheWorldByDefault) {
  const Scenario s = parse(minimal());
  EXPECT_EQ(s.believed.parameters(), s.model.parameters());
}

TEST(ParseScenario, BelievedValuesOverrideTheWorldForTheControllersOnly) {
  const Scenario s = parse(minimal() + kBelief);
  const Model& b = s.believed;
  EXPECT_EQ(b.m(), 1.3);
  EXPECT_EQ(b.J(), 1.1);
  EXPECT_EQ(b.m_vehicle(1), 3.4);
  EXPECT_EQ(b.l(1), 1.15);
  EXPECT_EQ(b.d(1), -0.95);
  EXPECT_EQ(b.m_vehicle(0), 2.22) << "vehicle 1 is not in the belief: the world's values";
  EXPECT_EQ(b.l(0), 1.45);
  EXPECT_EQ(s.model.l(1), 1.2) << "the plant keeps the world";
  EXPECT_EQ(s.model.m(), 1.48);
  // The controllers are designed for the belief: vehicle 2's mass estimate
  // defaults to its believed mass, and the gains differ from the world's design.
  EXPECT_EQ(s.control.vehicles[1].vehicle_mass_estimate, 3.4);
  const Scenario world_only = parse(minimal());
  EXPECT_NE(s.control.vehicles[1].gains.kp_x, world_only.control.vehicles[1].gains.kp_x);
}

TEST(ParseScenario, BelievedRefusesWhatCannotBeAModel) {
  EXPECT_THAT(error_of(minimal() + "[control.believed]\ncable_length = 1.0\n"), HasSubstr("cable_length"));
  EXPECT_THAT(error_of(minimal() + "[control.believed]\nbar_mass = -1.0\n"), HasSubstr("bar_mass"));
  EXPECT_THAT(error_of(minimal() + "[control.believed]\n[[control.believed.vehicle]]\nid = 1\nattachment = -0.5\n"),
              HasSubstr("opposite signs"));
  EXPECT_THAT(error_of(minimal() + "[control.believed]\n[[control.believed.vehicle]]\nid = 3\n"), HasSubstr("id"));
}

}  // namespace
}  // namespace barsim
