#include "core/model/attitude_loop.hpp"

#include <gtest/gtest.h>
#include <cmath>

#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

/// Fine RK4 integration of r' = S(k_r S(r) u/|u|) r (paper eq. 6).
Vector3 integrate_rk4(double k_r, Vector3 r, const Vector3& u, double t, int steps) {
  const double h = t / steps;
  for (int s = 0; s < steps; ++s) {
    const Vector3 k1 = attitude_rate<double>(k_r, r, u);
    const Vector3 k2 = attitude_rate<double>(k_r, r + 0.5 * h * k1, u);
    const Vector3 k3 = attitude_rate<double>(k_r, r + 0.5 * h * k2, u);
    const Vector3 k4 = attitude_rate<double>(k_r, r + h * k3, u);
    r += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return r;
}

TEST(AttitudeLoop, ExactStepMatchesFineIntegrationOfEq6) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 r0 = test::random_unit(rng);
    const Vector3 u = test::random_vector(rng, 10.0);
    const double k_r = 0.5 + trial * 0.3, dt = 0.05 + 0.02 * trial;
    const Vector3 exact = attitude_step(k_r, r0, u, dt);
    EXPECT_LT((exact - integrate_rk4(k_r, r0, u, dt, 2000)).norm(), 1e-10);
    EXPECT_NEAR(exact.norm(), 1.0, 1e-15);
  }
}

TEST(AttitudeLoop, HalfAngleDecaysExponentially) {
  const Vector3 u(0, 0, 5.0);
  const Vector3 r0 = Vector3(1.0, 0.0, 0.2).normalized();
  const double k_r = 3.0, dt = 0.4;
  const double alpha0 = std::acos(r0.dot(u.normalized()));
  const double alpha = std::acos(attitude_step(k_r, r0, u, dt).dot(u.normalized()));
  EXPECT_NEAR(std::tan(alpha / 2), std::tan(alpha0 / 2) * std::exp(-k_r * dt), 1e-14);
}

TEST(AttitudeLoop, StepsCompose) {
  std::mt19937 rng(22);
  const Vector3 r0 = test::random_unit(rng), u = test::random_vector(rng);
  const Vector3 once = attitude_step(2.0, r0, u, 0.3);
  const Vector3 twice = attitude_step(2.0, attitude_step(2.0, r0, u, 0.1), u, 0.2);
  EXPECT_LT((once - twice).norm(), 1e-14);
}

TEST(AttitudeLoop, AlignedAndAntipodalDirectionsStay) {
  const Vector3 u(0, 0, 3.0);
  EXPECT_LT((attitude_step(4.0, kE3, u, 1.0) - kE3).norm(), 1e-15);
  EXPECT_LT((attitude_step(4.0, -kE3, u, 1.0) + kE3).norm(), 1e-15);  // unstable equilibrium of eq. 6
}

TEST(AttitudeLoop, RateIsTangentToTheSphere) {
  std::mt19937 rng(23);
  const Vector3 r = test::random_unit(rng);
  EXPECT_NEAR(r.dot(attitude_rate<double>(4.0, r, test::random_vector(rng))), 0.0, 1e-14);
}

}  // namespace
}  // namespace barsim
