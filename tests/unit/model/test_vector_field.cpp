#include "core/model/vector_field.hpp"

#include <gtest/gtest.h>

#include "core/analysis/jacobian.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

std::array<VehicleLoopParameters, kVehicles> loop_parameters() { return {VehicleLoopParameters{4.0, 1.2}, {2.5, 0.7}}; }

TEST(VectorField, IsTangentToTheManifold) {
  // Paper eq. 8: f'(z) Z(z, u) = 0 on the manifold, for any input.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 100; ++trial) {
    const Model model = trial % 3 == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const SystemState z = test::random_manifold_state(model, rng);
    const std::array<Vector3, kVehicles> u{test::random_vector(rng, 20.0), test::random_vector(rng, 20.0)};
    Loads disturbance;
    if (trial % 2 == 1) {
      disturbance.bar_force = test::random_vector(rng, 3.0);
      disturbance.vehicle_force[1] = test::random_vector(rng, 3.0);
    }
    const SystemState dz = open_loop_field<double>(model, loop_parameters(), z, u, disturbance);
    const Eigen::Matrix<double, 8, 1> rate = constraint_jacobian(model, z) * dz.x;
    EXPECT_LT(rate.cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
  }
}

/// T_(R,o) of companion eq. 27b (positions shifted then rotated, velocities and directions rotated).
SystemState transform(const SystemState& z, const Matrix3& R, const Vector3& o) {
  SystemState out = z;
  out.p() = R * (z.p() - o);
  out.n() = R * z.n();
  out.v() = R * z.v();
  out.w() = R * z.w();
  for (int i = 0; i < kVehicles; ++i) {
    out.p_vehicle(i) = R * (z.p_vehicle(i) - o);
    out.v_vehicle(i) = R * z.v_vehicle(i);
    out.r(i) = R * z.r(i);
  }
  return out;
}

/// The same map on a tangent vector (no shift).
SystemState transform_rate(const SystemState& dz, const Matrix3& R) { return transform(dz, R, Vector3::Zero()); }

TEST(VectorField, IsInvariantUnderTranslationsAndRotationsAboutE3) {
  // Companion eqs. 28, 33 and 41: Z(T(z), R u) = T(Z(z, u)).
  std::mt19937 rng(32);
  const Model model = test::random_asymmetric_model(rng);
  for (int trial = 0; trial < 20; ++trial) {
    const double angle = std::uniform_real_distribution<double>(-3.1, 3.1)(rng);
    Matrix3 R;
    R << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
    const Vector3 o = test::random_vector(rng, 2.0);
    const SystemState z = test::random_manifold_state(model, rng);
    const std::array<Vector3, kVehicles> u{test::random_vector(rng, 20.0), test::random_vector(rng, 20.0)};
    auto shifted = loop_parameters();
    for (auto& v : shifted) v.target_height -= o(2);  // the integrators' reference moves with the frame
    const SystemState a = transform_rate(open_loop_field<double>(model, loop_parameters(), z, u), R);
    const SystemState b = open_loop_field<double>(model, shifted, transform(z, R, o), {R * u[0], R * u[1]});
    EXPECT_LT((a.x - b.x).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(VectorField, AttitudeAndIntegratorRowsFollowEqs6And7) {
  std::mt19937 rng(33);
  const Model model = test::experiment_model();
  const SystemState z = test::random_manifold_state(model, rng);
  const std::array<Vector3, kVehicles> u{test::random_vector(rng, 20.0), test::random_vector(rng, 20.0)};
  const SystemState dz = open_loop_field<double>(model, loop_parameters(), z, u);
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_LT((dz.r(i) - attitude_rate<double>(loop_parameters()[i].k_r, z.r(i), u[i])).norm(), 1e-15);
    EXPECT_DOUBLE_EQ(dz.xi(i), z.p_vehicle(i)(2) - loop_parameters()[i].target_height);
  }
}

}  // namespace
}  // namespace barsim
