#include "core/model/dynamics.hpp"

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "core/model/equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

/// Newton-Euler accelerations for prescribed tensions, written out
/// independently of the production code (bar: v', w'; vehicles: v_i').
struct Accelerations {
  Vector3 a_bar, alpha_bar;
  std::array<Vector3, kVehicles> a_vehicle;
};

Accelerations newton_euler(const Model& model, const MechanicalState& x, const Loads& loads,
                           const std::array<double, kVehicles>& T) {
  const Vector3 g(0, 0, -model.g());
  Accelerations a;
  Vector3 force = loads.bar_force, torque = loads.bar_torque - x.n() * x.n().dot(loads.bar_torque);
  for (int i = 0; i < kVehicles; ++i) {
    const Vector3 n_i = (x.p_vehicle(i) - x.p() - model.d(i) * x.n()) / model.l(i);
    force += T[i] * n_i;
    torque += (model.d(i) * x.n()).cross(T[i] * n_i);
    a.a_vehicle[i] = (loads.vehicle_force[i] - T[i] * n_i) / model.m_vehicle(i) + g;
  }
  a.a_bar = force / model.m() + g;
  a.alpha_bar = torque / model.J();
  return a;
}

/// Second time derivative of the cable constraint (p + d n - p_i)'(v + d w x n - v_i).
double constraint_acceleration(const Model& model, const MechanicalState& x, const Accelerations& a, int i) {
  const double d = model.d(i);
  const Vector3 e = x.p() + d * x.n() - x.p_vehicle(i);
  const Vector3 rho = x.v() + d * x.w().cross(x.n()) - x.v_vehicle(i);
  const Vector3 rho_dot = a.a_bar + d * (a.alpha_bar.cross(x.n()) + x.w().cross(x.w().cross(x.n()))) - a.a_vehicle[i];
  return rho.squaredNorm() + e.dot(rho_dot);
}

/// The tensions for which both constraint accelerations vanish, by solving
/// the 2x2 affine system directly.
std::array<double, kVehicles> direct_tensions(const Model& model, const MechanicalState& x, const Loads& loads) {
  Eigen::Vector2d c0;
  Eigen::Matrix2d A;
  for (int i = 0; i < kVehicles; ++i)
    c0(i) = constraint_acceleration(model, x, newton_euler(model, x, loads, {0, 0}), i);
  for (int j = 0; j < kVehicles; ++j) {
    std::array<double, kVehicles> unit{0, 0};
    unit[j] = 1.0;
    const Accelerations a = newton_euler(model, x, loads, unit);
    for (int i = 0; i < kVehicles; ++i) A(i, j) = constraint_acceleration(model, x, a, i) - c0(i);
  }
  const Eigen::Vector2d T = A.lu().solve(-c0);
  return {T(0), T(1)};
}

Loads random_loads(std::mt19937& rng, bool with_disturbance) {
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = test::random_vector(rng, 20.0) + Vector3(0, 0, 30.0);
  if (with_disturbance) {
    loads.bar_force = test::random_vector(rng, 5.0);
    loads.bar_torque = test::random_vector(rng, 2.0);
  }
  return loads;
}

TEST(Dynamics, TensionsOfEq13EqualTheDirectSolve) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Model model = trial % 2 == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const MechanicalState x = test::random_manifold_mechanical(model, rng);
    const Loads loads = random_loads(rng, trial % 4 >= 2);
    const auto T = cable_tensions(model, x, loads);
    const auto expected = direct_tensions(model, x, loads);
    for (int i = 0; i < kVehicles; ++i) EXPECT_NEAR(T[i], expected[i], 1e-9 * std::max(1.0, std::abs(expected[i])));
  }
}

TEST(Dynamics, DerivativeKeepsBothCableLengthsAtSecondOrder) {
  std::mt19937 rng(12);
  const Model model = test::random_asymmetric_model(rng);
  const MechanicalState x = test::random_manifold_mechanical(model, rng);
  const Loads loads = random_loads(rng, true);
  std::array<double, kVehicles> T{};
  const MechanicalState dx = mechanical_derivative(model, x, loads, &T);
  Accelerations a;
  a.a_bar = dx.v();
  a.alpha_bar = dx.w();
  a.a_vehicle = {dx.v_vehicle(0), dx.v_vehicle(1)};
  for (int i = 0; i < kVehicles; ++i) EXPECT_NEAR(constraint_acceleration(model, x, a, i), 0.0, 1e-10);
  EXPECT_NEAR(x.n().dot(dx.w()), 0.0, 1e-12);  // the bar does not spin about itself
}

TEST(Dynamics, TensionsDropOutOfTheLinearMomentum) {
  // Companion Remark 1: dP/dt = external forces only, P = m v + m1 v1 + m2 v2.
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const Model model = test::random_asymmetric_model(rng);
    const MechanicalState x = test::random_manifold_mechanical(model, rng);
    const Loads loads = random_loads(rng, true);
    const MechanicalState dx = mechanical_derivative(model, x, loads);
    const Vector3 dP = model.m() * dx.v() + model.m_vehicle(0) * dx.v_vehicle(0) + model.m_vehicle(1) * dx.v_vehicle(1);
    const double total_mass = model.m() + model.m_vehicle(0) + model.m_vehicle(1);
    const Vector3 external =
        loads.bar_force + loads.vehicle_force[0] + loads.vehicle_force[1] - total_mass * model.g() * kE3;
    EXPECT_LT((dP - external).norm(), 1e-10 * std::max(1.0, external.norm()));
  }
}

TEST(Dynamics, TensionsDropOutOfTheAngularMomentum) {
  // H_O = m p x v + J w + sum m_i p_i x v_i about the origin; only the
  // external forces' moments change it.
  std::mt19937 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const Model model = test::random_asymmetric_model(rng);
    const MechanicalState x = test::random_manifold_mechanical(model, rng);
    Loads loads = random_loads(rng, true);
    loads.bar_torque -= x.n() * x.n().dot(loads.bar_torque);  // a thin bar has no inertia about n
    const MechanicalState dx = mechanical_derivative(model, x, loads);
    Vector3 dH = model.m() * x.p().cross(dx.v()) + model.J() * dx.w();
    Vector3 moment = x.p().cross(loads.bar_force - model.m() * model.g() * kE3) + loads.bar_torque;
    for (int i = 0; i < kVehicles; ++i) {
      dH += model.m_vehicle(i) * x.p_vehicle(i).cross(dx.v_vehicle(i));
      moment += x.p_vehicle(i).cross(loads.vehicle_force[i] - model.m_vehicle(i) * model.g() * kE3);
    }
    // J d/dt w differs from d/dt (J w) only along n, where w' has no component.
    EXPECT_LT((dH - moment).norm(), 1e-9 * std::max(1.0, moment.norm()));
  }
}

TEST(Dynamics, TensionsAtEquilibriumEqualTheVehiclesExcessThrust) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 10; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    PoseSetpoint sp{test::random_vector(rng), std::uniform_real_distribution<double>(-3, 3)(rng), 0.0};
    const SystemState z = equilibrium_state(model, sp, {0, 0});
    Loads loads;
    for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = equilibrium_input(model, i);
    const auto T = cable_tensions(model, z.mechanical(), loads);
    for (int i = 0; i < kVehicles; ++i) {
      const double expected = (equilibrium_input(model, i) - model.m_vehicle(i) * model.g() * kE3).norm();
      EXPECT_NEAR(T[i], expected, 1e-10 * expected);
      EXPECT_GT(T[i], 0.0);
    }
  }
}

TEST(Dynamics, ThrustIsTheInputProjectedOnTheThrustDirection) {
  const Vector3 u(1.0, 2.0, 10.0);
  const Vector3 r = Vector3(0.1, 0.0, 1.0).normalized();
  const Vector3 thrust = thrust_from_input<double>(u, r);
  EXPECT_NEAR(thrust.cross(r).norm(), 0.0, 1e-15);  // along r (errata E1)
  EXPECT_NEAR(thrust.dot(r), u.dot(r), 1e-12);      // throttle U = u' r
}

}  // namespace
}  // namespace barsim
