#include "core/control/control_law.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <numbers>

#include "core/control/integral_equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(ControlLaw, GivesTheEquilibriumInputAtTheEquilibrium) {
  // Paper Problem 1: u^cl(z*) = u*, with xi* of errata E4 and m_hat = 0.
  std::mt19937 rng(81);
  for (int trial = 0; trial < 10; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
    const PoseSetpoint sp{test::random_vector(rng), std::uniform_real_distribution<double>(-3, 3)(rng), 0.0};
    const auto xi = equilibrium_integrators(model, c);
    const SystemState z = equilibrium_state(model, sp, xi);
    for (int j = 0; j < kVehicles; ++j) {
      const VehicleTarget t = make_vehicle_target(model, j, sp, c[j]);
      const Vector3 u = control_input<double>(model, j, c[j], t, z.mechanical(), xi[j]);
      EXPECT_LT((u - equilibrium_input(model, j)).norm(), 1e-11);
    }
  }
}

TEST(ControlLaw, GivesTheEquilibriumInputAtTheEquilibriumOfAnyPitchAndNormalForce) {
  // Companion eq. 36 at z_gamma: u^cl(z_gamma) = u_gamma of eq. 22, with the
  // integrators at xi* (the normal-force feedforward is exact, footnote 10).
  std::mt19937 rng(82);
  for (int trial = 0; trial < 20; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
    const PoseSetpoint sp = test::random_attainable_setpoint(model, rng);
    const auto xi = equilibrium_integrators(model, c);
    const SystemState z = equilibrium_state(model, sp, xi);
    for (int j = 0; j < kVehicles; ++j) {
      const VehicleTarget t = make_vehicle_target(model, j, sp, c[j]);
      const Vector3 u = control_input<double>(model, j, c[j], t, z.mechanical(), xi[j]);
      EXPECT_LT((u - equilibrium_input(model, j, sp)).norm(), 1e-10) << "trial " << trial;
    }
  }
}

/// Paper eq. 12 for n* = e1, written out, with the integral sign of errata E3
/// and the yaw term of errata E5 (no factor l_j, sign reversed).
Vector3 paper_eq12(const Model& model, int j, const VehicleGains& k, const Vector3& p_target, const Vector3& u_hat,
                   const MechanicalState& x, double xi) {
  const double m = model.m_vehicle(j), d = model.d(j);
  const Vector3 e = x.p_vehicle(j) - p_target;
  const Vector3 v = x.v_vehicle(j);
  Vector3 u;
  u(0) = -m * (k.kp_x * e(0) + k.kd_x * v(0));
  u(1) = -m * (k.kp_y * e(1) + k.kd_y * v(1)) + m * d * (k.kp_psi * x.n()(1) + k.kd_psi * x.w()(2));
  u(2) = -m * (k.kp_z * e(2) + k.kd_z * v(2) + k.ki_z * xi);
  return u_hat + u;
}

TEST(ControlLaw, UnsaturatedLawIsPaperEq12WithTheErrata) {
  std::mt19937 rng(82);
  const Model model = test::random_asymmetric_model(rng);
  const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.3);
  const PoseSetpoint sp{Vector3(0.5, -1.0, 2.0), 0.0, 0.0};
  for (int trial = 0; trial < 20; ++trial) {
    const MechanicalState x = test::random_manifold_mechanical(model, rng);
    const double xi = std::normal_distribution<double>(0, 1)(rng);
    for (int j = 0; j < kVehicles; ++j) {
      const VehicleTarget t = make_vehicle_target(model, j, sp, c[j]);
      const Vector3 expected = paper_eq12(model, j, c[j].gains, t.p_target, t.u_feedforward, x, xi);
      EXPECT_LT((control_input<double>(model, j, c[j], t, x, xi) - expected).norm(), 1e-12);
    }
  }
}

TEST(ControlLaw, RotatesWithTheSetpoint) {
  // Companion eq. 46: u(z; gamma) = R_n* u(T_(R', p*)(z); gamma*).
  std::mt19937 rng(83);
  const Model model = test::random_asymmetric_model(rng);
  const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
  const PoseSetpoint sp{Vector3(1.0, 2.0, 0.5), 1.1, 0.0};
  const MechanicalState x = test::random_manifold_mechanical(model, rng);
  for (int j = 0; j < kVehicles; ++j) {
    const VehicleTarget t = make_vehicle_target(model, j, sp, c[j]);
    const VehicleTarget canonical = make_vehicle_target(model, j, PoseSetpoint{}, c[j]);
    MechanicalState y = x;
    y.p() = t.R.transpose() * (x.p() - sp.p_W);
    y.n() = t.R.transpose() * x.n();
    y.v() = t.R.transpose() * x.v();
    y.w() = t.R.transpose() * x.w();
    for (int i = 0; i < kVehicles; ++i) {
      y.p_vehicle(i) = t.R.transpose() * (x.p_vehicle(i) - sp.p_W);
      y.v_vehicle(i) = t.R.transpose() * x.v_vehicle(i);
    }
    const Vector3 a = control_input<double>(model, j, c[j], t, x, 0.4);
    const Vector3 b = t.R * control_input<double>(model, j, c[j], canonical, y, 0.4);
    EXPECT_LT((a - b).norm(), 1e-11);
  }
}

TEST(ControlLaw, TargetFollowsCompanionEq35) {
  const Model model = test::experiment_model();
  ControllerParameters c;
  c.vehicle_mass_estimate = 2.0;
  c.bar_mass_estimate = 1.0;
  const VehicleTarget t = make_vehicle_target(model, 0, PoseSetpoint{Vector3(1, 2, 3), std::numbers::pi / 2, 0}, c);
  EXPECT_LT((t.R * kE1 - kE2).norm(), 1e-15);  // longitudinal direction = n* seen from above
  EXPECT_LT((t.R * kE3 - kE3).norm(), 1e-15);  // (35c)
  EXPECT_NEAR(t.R.determinant(), 1.0, 1e-15);
  EXPECT_NEAR(t.u_feedforward(2), (2.0 + 0.5 * 1.0) * 9.81, 1e-12);  // eq. 24 with the estimates
  EXPECT_THAT(
      [&] {
        make_vehicle_target(model, 0, PoseSetpoint{Vector3::Zero(), 0.0, std::numbers::pi / 2}, c);
      },
      ::testing::Throws<std::invalid_argument>());
}

TEST(ControlLaw, SaturationBoundsEachChannelAndReportsIt) {
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
  c[0].saturation.position_x = 0.2;
  c[0].saturation.integral = 1.0;
  const VehicleTarget t = make_vehicle_target(model, 0, PoseSetpoint{}, c[0]);
  MechanicalState x;
  x.n() = kE1;
  x.p_vehicle(0) = t.p_target + Vector3(5.0, 0.0, 0.0);
  x.p_vehicle(1) = model.d(1) * kE1 + model.l(1) * kE3;
  unsigned flags = 0;
  const Vector3 u = control_input<double>(model, 0, c[0], t, x, 100.0, &flags);
  EXPECT_EQ(flags, saturation_bit(&SaturationLimits::position_x) | saturation_bit(&SaturationLimits::integral));
  EXPECT_NEAR(u(0), -model.m_vehicle(0) * c[0].gains.kp_x * saturate(0.2, 5.0), 1e-12);
  EXPECT_GT(u(2), t.u_feedforward(2) - model.m_vehicle(0) * 1.0);  // integral term within sigma
  control_input<double>(model, 0, c[0], t, x, 0.0, &flags);
  EXPECT_EQ(flags, saturation_bit(&SaturationLimits::position_x));
}

}  // namespace
}  // namespace barsim
