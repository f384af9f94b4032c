#include "core/control/integral_equilibrium.hpp"
#include "core/control/saturation.hpp"

#include <gtest/gtest.h>

#include "core/control/control_law.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(Saturation, HasThePropertiesOfEq47) {
  const double sigma = 0.7;
  EXPECT_EQ(saturate(sigma, 0.0), 0.0);
  for (double x : {-100.0, -2.0, -0.1, 0.05, 1.0, 30.0, 1e6}) {
    EXPECT_LT(std::abs(saturate(sigma, x)), sigma);
    EXPECT_EQ(saturate(sigma, -x), -saturate(sigma, x));
    EXPECT_GT(saturation_slope(sigma, x), 0.0);
    EXPECT_LE(saturation_slope(sigma, x), 1.0);
    const double h = 1e-6;
    EXPECT_NEAR(saturation_slope(sigma, x), (saturate(sigma, x + h) - saturate(sigma, x - h)) / (2 * h), 1e-6);
  }
  EXPECT_DOUBLE_EQ(saturation_slope(sigma, 0.0), 1.0);
  EXPECT_EQ(saturate(kNoSaturation, 12.5), 12.5);  // off: the identity
}

TEST(Saturation, InverseUndoesTheSaturation) {
  for (double x : {-3.0, -0.2, 0.0, 0.4, 5.0}) EXPECT_NEAR(saturate_inverse(1.5, saturate(1.5, x)), x, 1e-12);
  EXPECT_THROW(saturate_inverse(1.5, 1.5), std::domain_error);
  EXPECT_EQ(saturate_inverse(kNoSaturation, 7.0), 7.0);
}

SaturationLimits limits() {
  SaturationLimits s;
  s.position_x = s.position_y = 0.5;
  s.position_z = 0.3;
  s.velocity_x = s.velocity_y = s.velocity_z = 0.8;
  s.yaw_rate = 0.6;
  s.integral = 2.0;
  return s;
}

TEST(Saturation, InputBoundHoldsForAnyState) {
  // Companion eq. 50: |u_j - u_hat_j| <= u_bar_j for every state, however far
  // from the setpoint.
  std::mt19937 rng(71);
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains());
  for (auto& ci : c) ci.saturation = limits();
  const VehicleTarget target = make_vehicle_target(model, 0, PoseSetpoint{Vector3(0.4, -0.5, 0.4), 0.7, 0.0}, c[0]);
  const double bound = input_bound(model.m_vehicle(0), model.d(0), c[0].gains, c[0].saturation);
  double largest = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    MechanicalState x = test::random_manifold_mechanical(model, rng);
    x.x *= std::exponential_distribution<double>(0.2)(rng);  // far away and fast, too
    x.n().normalize();
    const double xi = std::normal_distribution<double>(0.0, 50.0)(rng);
    const double deviation = (control_input<double>(model, 0, c[0], target, x, xi) - target.u_feedforward).norm();
    largest = std::max(largest, deviation);
    ASSERT_LE(deviation, bound * (1 + 1e-12));
  }
  EXPECT_GT(largest, 0.8 * bound);  // the bound is not loose by much
}

TEST(Saturation, PrintedEq49IsNotABound) {
  // Eq. 49 adds the yaw and integral terms in quadrature to the lateral and
  // vertical terms they are summed with; a state that saturates both on the
  // same axis exceeds it.
  const Model model = test::experiment_model();
  auto c = test::designed_controllers(model, test::paper_base_gains());
  c[0].saturation = limits();
  const VehicleGains& k = c[0].gains;
  const SaturationLimits& s = c[0].saturation;
  const double d = model.d(0);
  // Eq. 49 as printed.
  const double X = k.kp_x * s.position_x + k.kd_x * s.velocity_x;
  const double Y = k.kp_y * s.position_y + k.kd_y * s.velocity_y;
  const double Z = k.kp_z * s.position_z + k.kd_z * s.velocity_z;
  const double yaw = d * (std::abs(k.kp_psi) + std::abs(k.kd_psi) * s.yaw_rate);
  const double printed = model.m_vehicle(0) * std::sqrt(X * X + Y * Y + Z * Z + yaw * yaw + s.integral * s.integral);
  const double triangle = input_bound(model.m_vehicle(0), d, k, s);
  EXPECT_GT(triangle, printed);
  // A state that drives the vertical P, D and integral channels to their limits together.
  const VehicleTarget target = make_vehicle_target(model, 0, PoseSetpoint{}, c[0]);
  MechanicalState x;
  x.n() = kE1;
  x.p_vehicle(0) = target.p_target - Vector3(0, 0, 1e4);
  x.v_vehicle(0) = Vector3(0, 0, -1e4);
  x.p_vehicle(1) = model.d(1) * kE1 + model.l(1) * kE3;
  const double deviation = (control_input<double>(model, 0, c[0], target, x, -1e6) - target.u_feedforward).norm();
  EXPECT_GT(deviation, printed * 1.01);
  EXPECT_LE(deviation, triangle);
}

TEST(Saturation, BoundIsInfiniteUnlessEveryChannelIsSaturated) {
  SaturationLimits s = limits();
  s.yaw_rate = kNoSaturation;
  EXPECT_TRUE(std::isinf(input_bound(2.0, 1.0, VehicleGains{}, s)));
  EXPECT_FALSE(s.all_finite());
}

}  // namespace
}  // namespace barsim
