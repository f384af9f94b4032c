// Unit tests for the plant's drag and wind (core/sim/plant.cpp with
// core/model/drag and core/sim/wind): dissipation in free motion, and a free
// system carried along by a constant wind until it moves with the air.
#include <gtest/gtest.h>

#include "core/model/equilibrium.hpp"
#include "core/sim/cable_impact.hpp"
#include "core/sim/plant.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

/// Loads that cancel gravity on every body: free flight, no thrust.
Loads weightless(const Model& m) {
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = m.m_vehicle(i) * m.g() * kE3;
  loads.bar_force = m.m() * m.g() * kE3;
  return loads;
}

TEST(PlantAir, FreeMotionWithDragNeverGainsEnergy) {
  std::mt19937 rng(161);
  const Model model = test::experiment_model();
  const MechanicalState start = test::random_manifold_mechanical(model, rng);
  ASSERT_GT(start.w().norm(), 0.1);
  const auto energy_after = [&](const DragSettings& drag, int steps, bool check_each) {
    PlantSettings settings;
    settings.drag = drag;
    Plant plant(model, settings, start);
    double E = kinetic_energy(model, plant.state());  // weightless: the mechanical energy
    for (int k = 0; k < steps; ++k) {
      plant.step(weightless(model));
      const double next = kinetic_energy(model, plant.state());
      if (check_each) {
        EXPECT_LE(next, E * (1.0 + 1e-13)) << "step " << k;
      }
      E = next;
    }
    return E;
  };
  const double E0 = kinetic_energy(model, start);
  EXPECT_NEAR(energy_after(DragSettings{}, 2000, false), E0, 1e-9 * E0) << "without drag it keeps its energy";
  EXPECT_LT(energy_after(test::some_drag(), 2000, true), 0.5 * E0);
  DragSettings bar_only;
  bar_only.bar_per_length = 0.5;
  bar_only.bar_length = 2.0;
  EXPECT_LT(energy_after(bar_only, 2000, true), 0.9 * E0);
}

TEST(PlantAir, AConstantWindCarriesAFreeSystemAlongUntilItMovesWithTheAir) {
  const Model model = test::experiment_model();
  PlantSettings settings;
  settings.cables.model = CableModel::kRigid;  // weightless, nothing else keeps the cables taut
  settings.drag.vehicle = {VehicleDrag{1.0, DragModel::kLinear}, VehicleDrag{1.5, DragModel::kLinear}};
  settings.drag.bar_per_length = 0.5;
  settings.drag.bar_length = 2.0;
  settings.wind.mean = Vector3(2.0, -1.0, 0.0);
  Plant plant(model, settings, equilibrium_state(model, PoseSetpoint{}, {0, 0}).mechanical());
  for (int k = 0; k < 20000; ++k) plant.step(weightless(model));
  const MechanicalState& x = plant.state();
  EXPECT_LT((x.v() - settings.wind.mean).norm(), 1e-6);
  for (int j = 0; j < kVehicles; ++j) EXPECT_LT((x.v_vehicle(j) - settings.wind.mean).norm(), 1e-6);
  EXPECT_LT(x.w().norm(), 1e-6);
}

}  // namespace
}  // namespace barsim
