// The closed loop in wind and with limited rotors (core/run/closed_loop.cpp
// through core/sim's actuators, drag and wind): a constant wind on the
// hovering system settles where the controllers' proportional terms balance
// the drag, and the rotors' bound holds through a climb and slows it.
#include <gtest/gtest.h>

#include "core/control/control_law.hpp"
#include "core/model/drag.hpp"
#include "core/run/closed_loop.hpp"

namespace barsim {
namespace {

constexpr const char* kWorld = R"(
[world.bar]
mass = 1.48
length = 2.0
inertia = 1.2933
drag_per_length = 0.2
[[world.vehicle]]
id = 1
mass = 2.22
cable_length = 1.45
drag = 0.3
[[world.vehicle]]
id = 2
mass = 3.53
cable_length = 1.2
drag = 0.5
drag_model = "quadratic"
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = 4.0
[initial]
integrators = "equilibrium"
)";

std::vector<StepRecord> run(const Scenario& s) {
  std::vector<StepRecord> records;
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { records.push_back(r); });
  return records;
}

TEST(ClosedLoopAir, AConstantWindSettlesWhereTheProportionalTermsBalanceTheDrag) {
  const Scenario s = parse_scenario(
      std::string(kWorld) + "[simulation]\nduration = 150\n[wind]\nvelocity = [1.5, 1.0, 0]\n", "t.toml");
  const std::vector<StepRecord> records = run(s);
  ASSERT_EQ(records.size(), static_cast<size_t>(s.simulation.steps() + 1));
  const StepRecord& end = records.back();
  const MechanicalState& x = end.x;
  EXPECT_LT(x.v().norm() + x.w().norm() + x.v_vehicle(0).norm() + x.v_vehicle(1).norm(), 1e-7) << "at rest";
  const PlantSettings plant = s.simulation.plant();
  const Loads drag = steady_wind_loads(plant.drag, plant.wind.mean, x);
  // At rest the thrusts, the drag and the weight balance.
  const Model& m = s.model;
  Vector3 total = drag.bar_force - (m.m() + m.m_vehicle(0) + m.m_vehicle(1)) * m.g() * kE3;
  for (int j = 0; j < kVehicles; ++j) total += end.command[j].thrust + drag.vehicle_force[j];
  EXPECT_LT(total.norm(), 1e-6);
  // Along x only the proportional terms act (yaw* = 0: the yaw term is along
  // e2, the integral along e3): sum_j m_j kp_x^j (p_j - p_j*)_x = drag_x.
  double restoring = 0.0;
  for (int j = 0; j < kVehicles; ++j) {
    const ControllerParameters& c = s.control.vehicles[j];
    const Vector3 target = make_vehicle_target(m, j, s.setpoints.front().setpoint, c).p_target;
    restoring += c.vehicle_mass_estimate * c.gains.kp_x * (x.p_vehicle(j) - target).x();
  }
  const double drag_x = drag.bar_force.x() + drag.vehicle_force[0].x() + drag.vehicle_force[1].x();
  EXPECT_GT(drag_x, 0.3);
  EXPECT_NEAR(restoring, drag_x, 1e-6);
  EXPECT_GT(x.p().x(), 0.01) << "blown downwind";
  EXPECT_GT(x.p().y(), 0.01) << "blown downwind";
}

TEST(ClosedLoopAir, TheRotorsBoundHoldsThroughAClimbAndSlowsIt) {
  const std::string climb = R"(
[simulation]
duration = 6
[[timeline.setpoint]]
time = 0
position = [0, 0, 0]
[[timeline.setpoint]]
time = 1
position = [0, 0, 1.5]
)";
  std::string limited = std::string(kWorld) + climb;
  limited.replace(limited.find("drag = 0.3\n"), 11, "drag = 0.3\nmax_thrust = 31\nmotor_time_constant = 0.08\n");
  const Scenario s = parse_scenario(limited, "t.toml");
  const Scenario free = parse_scenario(std::string(kWorld) + climb, "t.toml");
  ClosedLoopSimulation sim(s);
  double highest = 0.0, commanded = 0.0;
  sim.run([&](const StepRecord& r) {
    highest = std::max(highest, sim.plant().applied_thrust()[0].norm());
    commanded = std::max(commanded, r.command[0].thrust.norm());
  });
  EXPECT_GT(commanded, 32.0) << "the climb asks for more than the bound";
  EXPECT_LE(highest, 31.0 + 1e-12);
  EXPECT_GT(highest, 30.5);
  const std::vector<StepRecord> unlimited = run(free);
  const std::vector<StepRecord> bounded = run(s);
  const size_t at_2s = 200;
  EXPECT_LT(bounded[at_2s].x.p().z(), unlimited[at_2s].x.p().z() - 0.01) << "the bound slows the climb";
}

}  // namespace
}  // namespace barsim
