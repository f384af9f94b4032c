#include "core/model/equilibrium.hpp"

#include <gtest/gtest.h>
#include <numbers>

#include "core/model/vector_field.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(Equilibrium, OpenLoopFieldVanishesAtTheEquilibrium) {
  // Paper eqs. 9-10: Z(z*, u*) = 0, for any position, yaw and (F = 0) pitch.
  std::mt19937 rng(41);
  for (int trial = 0; trial < 30; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    std::uniform_real_distribution<double> angle(-3.0, 3.0), pitch(-1.0, 1.0);
    const PoseSetpoint sp{test::random_vector(rng), angle(rng), trial % 2 == 0 ? 0.0 : pitch(rng)};
    const SystemState z = equilibrium_state(model, sp, {0.3, -0.7});
    std::array<VehicleLoopParameters, kVehicles> loop;
    for (int i = 0; i < kVehicles; ++i) loop[i] = {4.0, vehicle_target_position(model, sp, i)(2)};
    const SystemState dz =
        open_loop_field<double>(model, loop, z, {equilibrium_input(model, 0), equilibrium_input(model, 1)});
    EXPECT_LT(dz.x.cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    EXPECT_LT(constraints<double>(model, z).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Equilibrium, InputsCarryTheWholeWeight) {
  std::mt19937 rng(42);
  const Model model = test::random_asymmetric_model(rng);
  const Vector3 total = equilibrium_input(model, 0) + equilibrium_input(model, 1);
  EXPECT_NEAR(total(2), (model.m() + model.m_vehicle(0) + model.m_vehicle(1)) * model.g(), 1e-12);
  EXPECT_EQ(total.head<2>(), Eigen::Vector2d::Zero());
}

TEST(Equilibrium, SymmetricAttachmentSplitsTheBarEvenly) {
  const Model model = test::experiment_model();  // d1 = -d2
  EXPECT_NEAR(equilibrium_input(model, 0)(2), (2.22 + 0.74) * 9.81, 1e-12);
  EXPECT_NEAR(hover_input(model, 1, 0.0, 3.53)(2), 3.53 * 9.81, 1e-12);  // m_hat = 0
}

TEST(Equilibrium, VehiclesHangVerticallyAboveTheirAttachments) {
  const Model model = test::experiment_model();
  const PoseSetpoint sp{Vector3(0.4, -0.5, 0.4), std::numbers::pi / 2, 0.0};
  const Vector3 n = bar_direction(sp.yaw, sp.pitch);
  EXPECT_LT((n - kE2).norm(), 1e-15);
  EXPECT_LT((vehicle_target_position(model, sp, 0) - Vector3(0.4, 0.5, 1.85)).norm(), 1e-15);
  EXPECT_LT((vehicle_target_position(model, sp, 1) - Vector3(0.4, -1.5, 1.6)).norm(), 1e-15);
}

TEST(Equilibrium, BarDirectionConvention) {
  const Vector3 n = bar_direction(0.3, 0.2);
  EXPECT_NEAR(n(2), std::sin(0.2), 1e-15);
  EXPECT_NEAR(std::atan2(n(1), n(0)), 0.3, 1e-15);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace barsim
