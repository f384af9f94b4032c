#include "core/control/integral_equilibrium.hpp"
#include "core/control/vehicle_controller.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/model/attitude_loop.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(VehicleController, UpdateReturnsThrustAndAdvancesItsOnboardState) {
  std::mt19937 rng(91);
  const Model model = test::experiment_model();
  const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
  VehicleController controller(model, 1, c[1]);
  const PoseSetpoint sp{Vector3(0.4, -0.5, 0.4), 1.0, 0.0};
  controller.set_setpoint(sp);
  const Vector3 r0 = Vector3(0.1, -0.05, 1.0).normalized();
  controller.reset(r0, 0.25);
  const MechanicalState x = test::random_manifold_mechanical(model, rng);
  const double dt = 0.01;

  const VehicleCommand cmd = controller.update(x, dt);
  const VehicleTarget t = make_vehicle_target(model, 1, sp, c[1]);
  EXPECT_LT((cmd.u - control_input<double>(model, 1, c[1], t, x, 0.25)).norm(), 1e-15);
  EXPECT_LT((cmd.thrust - cmd.u.dot(r0) * r0).norm(), 1e-12);  // u_bar = (u' r) r, errata E1
  EXPECT_EQ(cmd.r, r0);
  EXPECT_EQ(cmd.xi, 0.25);
  // The state the command was computed from, as the law was given it.
  EXPECT_EQ(cmd.measured.p_vehicle, x.p_vehicle(1));
  EXPECT_EQ(cmd.measured.v_vehicle, x.v_vehicle(1));
  EXPECT_EQ(cmd.measured.n, x.n());
  EXPECT_EQ(cmd.measured.yaw_rate, x.w()(2));
  // xi' = e3'(p_j - p_j*) (paper eq. 7), forward Euler over the step.
  EXPECT_DOUBLE_EQ(controller.xi(), 0.25 + dt * (x.p_vehicle(1)(2) - t.p_target(2)));
  EXPECT_LT((controller.r() - attitude_step(c[1].gains.k_r, r0, cmd.u, dt)).norm(), 1e-15);
}

TEST(VehicleController, AFullyActuatedVehicleAppliesItsDesiredForce) {
  std::mt19937 rng(93);
  const Model model = test::experiment_model();
  const auto c = barsim::designed_controllers(model, test::paper_base_gains(), SaturationLimits{}, 0.0,
                                              {model.m_vehicle(0), model.m_vehicle(1)}, {true, false});
  ASSERT_TRUE(fully_actuated(c[0].gains));
  VehicleController controller(model, 0, c[0]);
  controller.reset(Vector3(0.3, 0.0, 1.0).normalized(), 0.1);
  for (int k = 0; k < 3; ++k) {
    const VehicleCommand cmd = controller.update(test::random_manifold_mechanical(model, rng), 0.01);
    EXPECT_EQ(cmd.thrust, cmd.u);  // k_r -> infinity: no attitude lag
    EXPECT_LT((cmd.r - cmd.u.normalized()).norm(), 1e-15);
    EXPECT_EQ(cmd.r_next, cmd.r);
    EXPECT_TRUE(cmd.thrust.allFinite());
  }
}

TEST(VehicleController, IntegratorEquilibriumIsErrata4) {
  // xi_j* = -g (m - m_hat) d_i / (m_j ki_z^j (d_i - d_j)), i the other vehicle.
  std::mt19937 rng(92);
  const Model model = test::random_asymmetric_model(rng);
  for (double m_hat : {0.0, 0.4 * model.m(), model.m()}) {
    const auto c = test::designed_controllers(model, test::paper_base_gains(), m_hat);
    const auto xi = equilibrium_integrators(model, c);
    for (int j = 0; j < kVehicles; ++j) {
      const int i = 1 - j;
      const double expected = -model.g() * (model.m() - m_hat) * model.d(i) /
                              (model.m_vehicle(j) * c[j].gains.ki_z * (model.d(i) - model.d(j)));
      EXPECT_NEAR(xi[j], expected, 1e-12 * std::max(1.0, std::abs(expected)));
    }
  }
}

TEST(VehicleController, SaturatedIntegratorEquilibriumIsEq51) {
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
  for (auto& ci : c) ci.saturation.integral = 5.0;
  const auto xi = equilibrium_integrators(model, c);
  for (int j = 0; j < kVehicles; ++j) {
    const double needed =
        (hover_input(model, j, 0.0, model.m_vehicle(j))(2) - equilibrium_input(model, j)(2)) / model.m_vehicle(j);
    EXPECT_NEAR(saturate(5.0, c[j].gains.ki_z * xi[j]), needed, 1e-12);
  }
  for (auto& ci : c) ci.saturation.integral = 0.5;  // cannot carry the bar's weight
  EXPECT_THAT([&] { equilibrium_integrators(model, c); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("expected sigma_i,z >")));
}

}  // namespace
}  // namespace barsim
