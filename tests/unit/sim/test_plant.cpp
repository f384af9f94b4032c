#include "core/sim/plant.hpp"

#include <gtest/gtest.h>

#include "core/model/equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

double kinetic_energy(const Model& m, const MechanicalState& x) {
  return 0.5 * (m.m() * x.v().squaredNorm() + m.J() * x.w().squaredNorm() +
                m.m_vehicle(0) * x.v_vehicle(0).squaredNorm() + m.m_vehicle(1) * x.v_vehicle(1).squaredNorm());
}

Vector3 momentum(const Model& m, const MechanicalState& x) {
  return m.m() * x.v() + m.m_vehicle(0) * x.v_vehicle(0) + m.m_vehicle(1) * x.v_vehicle(1);
}

/// Loads that cancel gravity on every body: free flight, no thrust.
Loads weightless(const Model& m) {
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = m.m_vehicle(i) * m.g() * kE3;
  loads.bar_force = m.m() * m.g() * kE3;
  return loads;
}

TEST(Plant, FreeFlightConservesEnergyAndMomentumOverAMillionSteps) {
  std::mt19937 rng(161);
  const Model model = test::experiment_model();
  PlantSettings rigid;  // the constrained system's invariants: no cable may go slack
  rigid.cables.model = CableModel::kRigid;
  Plant plant(model, rigid, test::random_manifold_mechanical(model, rng));
  const Loads loads = weightless(model);
  const double E0 = kinetic_energy(model, plant.state());
  const Vector3 P0 = momentum(model, plant.state());
  ASSERT_GT(plant.state().w().norm(), 0.1);  // spinning, so the cables carry load
  double worst_residual = 0.0;
  for (int k = 0; k < 1'000'000; ++k) {
    plant.step(loads);
    worst_residual = std::max(worst_residual, plant.residual());
  }
  EXPECT_LT(worst_residual, 1e-9);
  // Measured: |dE/E| ~ 1e-7 and |dP| ~ 4e-12 after 1e4 s at h = 0.01 s.
  EXPECT_LT(std::abs(kinetic_energy(model, plant.state()) - E0) / E0, 1e-6);
  EXPECT_LT((momentum(model, plant.state()) - P0).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(plant.time(), 1e4);
  EXPECT_EQ(plant.step_index(), 1'000'000);
}

TEST(Plant, WithoutPositionProjectionTheConstraintsDrift) {
  // The position projection is what holds the residual at round-off; with
  // only the velocity projection the cable lengths drift with the RK4 error.
  std::mt19937 rng(161);
  const Model model = test::experiment_model();
  const MechanicalState start = test::random_manifold_mechanical(model, rng);
  PlantSettings settings;
  settings.step = 0.05;
  Plant projected(model, settings, start);
  settings.projection.max_iterations = 0;
  Plant drifting(model, settings, start);
  for (int k = 0; k < 20'000; ++k) {
    projected.step(weightless(model));
    drifting.step(weightless(model));
  }
  EXPECT_LT(projected.residual(), 1e-12);
  EXPECT_GT(drifting.residual(), 1e3 * projected.residual());
}

TEST(Plant, HoverAtEquilibriumStaysPut) {
  const Model model = test::experiment_model();
  const PoseSetpoint sp{Vector3(0.4, -0.5, 0.4), 1.2, 0.0};
  Plant plant(model, PlantSettings{}, equilibrium_state(model, sp, {0, 0}).mechanical());
  const MechanicalState start = plant.state();
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = equilibrium_input(model, i);
  for (int k = 0; k < 1000; ++k) plant.step(loads);
  EXPECT_LT((plant.state().x - start.x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Plant, TensionsUseTheLoadsOfThePreviousStep) {
  const Model model = test::experiment_model();
  const MechanicalState x = equilibrium_state(model, PoseSetpoint{}, {0, 0}).mechanical();
  Plant plant(model, PlantSettings{}, x);
  for (int i = 0; i < kVehicles; ++i) {  // before any step: the hover thrust u*
    EXPECT_NEAR(plant.tensions()[i], (equilibrium_input(model, i) - model.m_vehicle(i) * model.g() * kE3).norm(),
                1e-10);
  }
  Loads loads;
  loads.vehicle_force = {Vector3(0, 0, 40.0), Vector3(0, 0, 35.0)};
  const StepDiagnostics& d = plant.step(loads);
  const auto T = plant.tensions();
  EXPECT_EQ(T, cable_tensions(model, plant.state(), loads));
  EXPECT_GT(d.min_tension[0], 0.0);
}

TEST(Plant, SubstepsRefineTheSameStep) {
  std::mt19937 rng(162);
  const Model model = test::experiment_model();
  const MechanicalState x = test::random_manifold_mechanical(model, rng);
  PlantSettings coarse, fine;
  fine.substeps = 8;
  Plant a(model, coarse, x), b(model, fine, x);
  const Loads loads = weightless(model);
  for (int k = 0; k < 100; ++k) {
    a.step(loads);
    b.step(loads);
  }
  EXPECT_EQ(a.time(), b.time());
  EXPECT_LT((a.state().x - b.state().x).cwiseAbs().maxCoeff(), 1e-6);  // RK4 at h = 0.01 is already accurate
}

TEST(Plant, RejectsANonPositiveStep) {
  const Model model = test::experiment_model();
  PlantSettings bad;
  bad.step = 0.0;
  EXPECT_THROW(Plant(model, bad, MechanicalState{}), std::invalid_argument);
}

}  // namespace
}  // namespace barsim
