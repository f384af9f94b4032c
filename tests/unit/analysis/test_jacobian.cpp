#include "core/analysis/jacobian.hpp"

#include <gtest/gtest.h>

#include "core/control/integral_equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

struct Fixture {
  Model model = test::experiment_model();
  std::array<ControllerParameters, kVehicles> controllers = test::designed_controllers(model, test::paper_base_gains());
  ClosedLoopLaw law{model, controllers, PoseSetpoint{}};
  SystemState z_star = equilibrium_state(model, PoseSetpoint{}, equilibrium_integrators(model, controllers));
};

TEST(Jacobian, ComplexStepAgreesWithCentralDifferences) {
  Fixture f;
  const Matrix32 cs = closed_loop_jacobian(f.model, f.law, f.z_star);
  const Matrix32 fd = closed_loop_jacobian_fd(f.model, f.law, f.z_star);
  EXPECT_LT((cs - fd).cwiseAbs().maxCoeff(), 1e-7 * cs.cwiseAbs().maxCoeff());
  EXPECT_GT(cs.cwiseAbs().maxCoeff(), 1.0);
}

TEST(Jacobian, ComplexStepIsExactForAPolynomial) {
  const auto f = [](const Eigen::Matrix<std::complex<double>, 2, 1>& x) {
    Eigen::Matrix<std::complex<double>, 2, 1> y;
    y << x(0) * x(0) * x(1), x(1) * x(1) * x(1) - x(0);
    return y;
  };
  const Eigen::Matrix2d D = complex_step_jacobian<2>(f, Eigen::Vector2d(1.5, -2.0));
  EXPECT_DOUBLE_EQ(D(0, 0), 2 * 1.5 * -2.0);
  EXPECT_DOUBLE_EQ(D(0, 1), 1.5 * 1.5);
  EXPECT_DOUBLE_EQ(D(1, 0), -1.0);
  EXPECT_DOUBLE_EQ(D(1, 1), 3 * 4.0);
}

TEST(Jacobian, ProjectionSendsTheNormalDirectionsToMinusLambda) {
  // Paper eq. 19: f'(z*) A = -lambda f'(z*), and on tangent vectors A acts as
  // the tangent part of DZ^cl.
  Fixture f;
  const double lambda = 3.7;
  const Matrix32 DZ = closed_loop_jacobian(f.model, f.law, f.z_star);
  const ConstraintJacobian F = constraint_jacobian(f.model, f.z_star);
  const Matrix32 A = projected_jacobian(DZ, F, lambda);
  EXPECT_LT((F * A + lambda * F).cwiseAbs().maxCoeff(), 1e-12);
  // A tangent vector: the null space of F.
  Eigen::FullPivLU<Eigen::MatrixXd> lu(F);
  const Eigen::MatrixXd tangent = lu.kernel();
  ASSERT_EQ(tangent.cols(), 24);
  const Eigen::MatrixXd tangent_part_of_DZ = (A - DZ) * tangent;
  // (A - DZ) t = -F^+ F DZ t is normal: F^+ F applied to it changes nothing.
  const Eigen::MatrixXd normal = F.transpose() * (F * F.transpose()).inverse() * F;
  EXPECT_LT((normal * tangent_part_of_DZ - tangent_part_of_DZ).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace barsim
