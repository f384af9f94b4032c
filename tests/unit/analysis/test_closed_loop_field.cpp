#include "core/analysis/closed_loop_field.hpp"

#include <gtest/gtest.h>

#include "core/control/integral_equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(ClosedLoopField, VanishesAtTheClosedLoopEquilibrium) {
  // Paper eq. 14 with xi* of errata E4: Z^cl(z*) = 0.
  std::mt19937 rng(111);
  for (int trial = 0; trial < 10; ++trial) {
    const Model model = trial == 0 ? test::experiment_model() : test::random_asymmetric_model(rng);
    const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.0);
    const PoseSetpoint sp{test::random_vector(rng), 0.3 * trial, 0.0};
    const ClosedLoopLaw law(model, c, sp);
    const SystemState z = equilibrium_state(model, sp, equilibrium_integrators(model, c));
    EXPECT_LT(closed_loop_field<double>(model, law, z).x.cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(ClosedLoopField, IsTheOpenLoopFieldUnderTheLaw) {
  std::mt19937 rng(112);
  const Model model = test::random_asymmetric_model(rng);
  const auto c = test::designed_controllers(model, test::paper_base_gains(), 0.5);
  const ClosedLoopLaw law(model, c, PoseSetpoint{Vector3(0, 1, 2), 0.4, 0.0});
  const SystemState z = test::random_manifold_state(model, rng);
  std::array<Vector3, kVehicles> u;
  for (int j = 0; j < kVehicles; ++j)
    u[j] = control_input<double>(model, j, c[j], law.targets[j], z.mechanical(), z.xi(j));
  const SystemState expected = open_loop_field<double>(model, law.loop_parameters(), z, u);
  EXPECT_EQ(closed_loop_field<double>(model, law, z).x, expected.x);
  EXPECT_EQ(law.loop_parameters()[1].k_r, c[1].gains.k_r);
  EXPECT_EQ(law.loop_parameters()[0].target_height, law.targets[0].p_target(2));
}

}  // namespace
}  // namespace barsim
