#include "core/sim/projection.hpp"

#include <gtest/gtest.h>

#include "core/model/constraints.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

Vector3 momentum(const Model& m, const MechanicalState& x) {
  return m.m() * x.v() + m.m_vehicle(0) * x.v_vehicle(0) + m.m_vehicle(1) * x.v_vehicle(1);
}

Vector3 mass_centre(const Model& m, const MechanicalState& x) {
  return (m.m() * x.p() + m.m_vehicle(0) * x.p_vehicle(0) + m.m_vehicle(1) * x.p_vehicle(1)) /
         (m.m() + m.m_vehicle(0) + m.m_vehicle(1));
}

TEST(Projection, BringsAPerturbedStateBackOntoTheManifold) {
  std::mt19937 rng(151);
  const Model model = test::random_asymmetric_model(rng);
  for (int trial = 0; trial < 50; ++trial) {
    MechanicalState x = test::random_manifold_mechanical(model, rng);
    x.x += 1e-3 * Eigen::Matrix<double, 24, 1>::Random();
    const Vector3 P = momentum(model, x);
    const Vector3 c = mass_centre(model, x);
    const int iterations = project_positions(model, x, ProjectionSettings{});
    project_velocities(model, x);
    EXPECT_LT(constraint_residual(model, x), 1e-13);
    EXPECT_LE(iterations, 4);
    // Mass-weighted corrections are internal: momentum and centre of mass stay.
    EXPECT_LT((momentum(model, x) - P).norm(), 1e-13);
    EXPECT_LT((mass_centre(model, x) - c).norm(), 1e-13);
  }
}

TEST(Projection, LeavesAStateOnTheManifoldUnchanged) {
  std::mt19937 rng(152);
  const Model model = test::experiment_model();
  const MechanicalState x = test::random_manifold_mechanical(model, rng);
  MechanicalState y = x;
  EXPECT_EQ(project_positions(model, y, ProjectionSettings{}), 0);
  project_velocities(model, y);
  EXPECT_LT((y.x - x.x).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Projection, VelocityProjectionIsExactInOneStep) {
  std::mt19937 rng(153);
  const Model model = test::experiment_model();
  MechanicalState x = test::random_manifold_mechanical(model, rng);
  x.x.tail<12>() += Eigen::Matrix<double, 12, 1>::Random();
  project_velocities(model, x);
  EXPECT_LT(std::abs(x.n().dot(x.w())), 1e-14);
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_LT(std::abs(cable_vector(model, x, i).dot(cable_relative_velocity(model, x, i))), 1e-13);
  }
}

}  // namespace
}  // namespace barsim
