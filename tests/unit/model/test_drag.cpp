// Unit tests for core/model/drag: the drag forms against their definitions
// (the bar's against the distributed drag integrated along it) and the
// steady loads of a wind at rest.
#include "core/model/drag.hpp"

#include <gtest/gtest.h>

#include "core/model/equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(Drag, VehicleDragOpposesTheVelocityRelativeToTheAir) {
  const Vector3 v(1.0, -2.0, 0.5), air(3.0, 1.0, 0.0);
  const Vector3 relative = v - air;  // (-2, -3, 0.5)
  const Vector3 linear = vehicle_drag({0.7, DragModel::kLinear}, v, air);
  EXPECT_LT((linear - (-0.7 * relative)).norm(), 1e-15);
  const Vector3 quadratic = vehicle_drag({0.7, DragModel::kQuadratic}, v, air);
  EXPECT_NEAR(quadratic.norm(), 0.7 * relative.squaredNorm(), 1e-13);
  EXPECT_LT((quadratic.normalized() + relative.normalized()).norm(), 1e-15);
  EXPECT_EQ(vehicle_drag({0.7, DragModel::kQuadratic}, air, air), Vector3::Zero());
}

TEST(Drag, TheBarsDragIsTheCrosswiseDragIntegratedAlongItsLength) {
  // Midpoint rule over the bar, s in [-L/2, L/2]: the point at s moves at
  // v + s w x n; its drag per length is -c_b P (that - w_air); its moment
  // about p is s n x (the drag).
  std::mt19937 rng(5);
  const DragSettings drag = test::some_drag();
  MechanicalState x;
  x.n() = test::random_unit(rng);
  x.v() = test::random_vector(rng);
  x.w() = test::random_vector(rng);
  x.w() -= x.n() * x.n().dot(x.w());
  const Vector3 air = test::random_vector(rng, 2.0);
  Loads loads;
  add_drag(drag, x, air, loads);
  const Matrix3 P = Matrix3::Identity() - x.n() * x.n().transpose();
  const double L = drag.bar_length;
  const int pieces = 20000;
  Vector3 force = Vector3::Zero(), torque = Vector3::Zero();
  for (int i = 0; i < pieces; ++i) {
    const double s = -L / 2.0 + (i + 0.5) * L / pieces;
    const Vector3 df = -drag.bar_per_length * P * (x.v() + s * x.w().cross(x.n()) - air) * (L / pieces);
    force += df;
    torque += s * x.n().cross(df);
  }
  EXPECT_LT((loads.bar_force - force).norm(), 1e-10 * force.norm());
  EXPECT_LT((loads.bar_torque - torque).norm(), 1e-8 * torque.norm());
  EXPECT_NEAR(loads.bar_force.dot(x.n()), 0.0, 1e-14) << "crosswise only";
}

TEST(Drag, SteadyWindLoadsAreTheDragOfTheMeanWindAtRest) {
  const Model model = test::experiment_model();
  const Vector3 mean(3.0, 4.0, 0.0);
  MechanicalState x = equilibrium_state(model, PoseSetpoint{}, {0, 0}).mechanical();  // n = e1
  x.v() = Vector3(1.0, 1.0, 1.0);                                                     // the velocities are set to zero
  x.w() = Vector3(0.0, 1.0, 0.0);
  x.v_vehicle(0) = Vector3(5.0, 0.0, 0.0);
  const Loads loads = steady_wind_loads(test::some_drag(), mean, x);
  EXPECT_LT((loads.vehicle_force[0] - Vector3(1.2, 1.6, 0.0)).norm(), 1e-14);               // c w
  EXPECT_LT((loads.vehicle_force[1] - 0.25 * 5.0 * Vector3(3.0, 4.0, 0.0)).norm(), 1e-14);  // c |w| w
  EXPECT_LT((loads.bar_force - 0.3 * 2.0 * Vector3(0.0, 4.0, 0.0)).norm(), 1e-14);          // c_b L P w
  EXPECT_EQ(loads.bar_torque, Vector3::Zero());
}

}  // namespace
}  // namespace barsim
