#include "core/model/equilibrium.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "core/model/dynamics.hpp"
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

TEST(Equilibrium, OpenLoopFieldVanishesAtTheEquilibriumOfAnyPitchAndNormalForce) {
  // Companion eqs. 22-23: Z(z_gamma, u_gamma) = 0 for any gamma = (p*, n*, F*)
  // whose cables are taut, and the cables pull with the tensions it gives.
  std::mt19937 rng(43);
  for (int trial = 0; trial < 40; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const PoseSetpoint sp = test::random_attainable_setpoint(model, rng);
    ASSERT_FALSE(equilibrium_problem(model, sp)) << *equilibrium_problem(model, sp);
    const SystemState z = equilibrium_state(model, sp, {0.3, -0.7});
    std::array<VehicleLoopParameters, kVehicles> loop;
    for (int i = 0; i < kVehicles; ++i) loop[i] = {4.0, vehicle_target_position(model, sp, i)(2)};
    const std::array<Vector3, kVehicles> u{equilibrium_input(model, 0, sp), equilibrium_input(model, 1, sp)};
    const SystemState dz = open_loop_field<double>(model, loop, z, u);
    EXPECT_LT(dz.x.cwiseAbs().maxCoeff(), 1e-11) << "trial " << trial;
    EXPECT_LT(constraints<double>(model, z).cwiseAbs().maxCoeff(), 1e-13);
    Loads loads;
    loads.vehicle_force = u;
    const std::array<double, kVehicles> tensions = cable_tensions<double>(model, z.mechanical(), loads);
    for (int i = 0; i < kVehicles; ++i) {
      EXPECT_NEAR(tensions[i], equilibrium_cable(model, i, sp).tension, 1e-9 * tensions[i]) << "trial " << trial;
    }
    // Cable 1 pulls the bar's end along n* with +-F* besides its share of the bar's weight (eq. 16d).
    const Vector3 n = bar_direction(sp.yaw, sp.pitch);
    const double side0 = model.d(0) > 0.0 ? 1.0 : -1.0;
    const Vector3 pull0 = equilibrium_cable(model, 0, sp).tension * equilibrium_cable(model, 0, sp).n_W;
    const double share0 = model.d(1) / (model.d(1) - model.d(0));
    EXPECT_NEAR(n.dot(pull0 - share0 * model.m() * model.g() * kE3), side0 * sp.normal_force,
                1e-9 * (1.0 + std::abs(sp.normal_force)));
  }
}

TEST(Equilibrium, WithoutANormalForceTheCablesAreVerticalAndTheInputsThoseOfEq24) {
  std::mt19937 rng(44);
  const Model model = test::random_asymmetric_model(rng);
  const PoseSetpoint sp{Vector3(0.4, -0.5, 0.4), 0.7, 0.3, 0.0};
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_EQ(equilibrium_input(model, i, sp), equilibrium_input(model, i));
    EXPECT_EQ(equilibrium_cable(model, i, sp).n_W, kE3);
    EXPECT_EQ(vehicle_target_position(model, sp, i),
              sp.p_W + model.d(i) * bar_direction(sp.yaw, sp.pitch) + model.l(i) * kE3);  // eq. 25
  }
}

TEST(Equilibrium, ATensionedBarTiltsTheCablesOutward) {
  // F* > 0 pulls the ends apart: each vehicle leans away from the centre.
  const Model model = test::experiment_model();  // d1 > 0 > d2
  const PoseSetpoint sp{Vector3::Zero(), 0.0, 0.0, 5.0};
  EXPECT_GT(equilibrium_cable(model, 0, sp).n_W(0), 0.0);
  EXPECT_LT(equilibrium_cable(model, 1, sp).n_W(0), 0.0);
  EXPECT_GT(vehicle_target_position(model, sp, 0)(0), model.d(0));
}

TEST(Equilibrium, ASetpointThatWouldNeedACableToPushIsNamed) {
  // Companion Remark 6: a compression larger than the weight a cable carries
  // along a pitched bar puts the lower vehicle below the bar.
  const Model model = test::experiment_model();
  const double weight = model.m() * model.g();
  const PoseSetpoint sp{Vector3::Zero(), 0.0, 0.5, -3.0 * weight};
  const auto problem = equilibrium_problem(model, sp);
  ASSERT_TRUE(problem);
  EXPECT_THAT(*problem, testing::HasSubstr("would need a tension of -"));
  EXPECT_THAT(*problem, testing::HasSubstr("companion Remark 6"));
  EXPECT_FALSE(equilibrium_problem(model, PoseSetpoint{Vector3::Zero(), 0.0, 0.5, 0.2 * weight}));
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
