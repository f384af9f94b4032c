#include "core/model/constraints.hpp"

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "core/analysis/jacobian.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

TEST(Constraints, VanishOnTheManifold) {
  std::mt19937 rng(1);
  const Model model = test::experiment_model();
  for (int trial = 0; trial < 50; ++trial) {
    const SystemState z = test::random_manifold_state(model, rng);
    EXPECT_LT(constraints<double>(model, z).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(constraint_residual(model, z.mechanical()), 1e-12);
  }
}

TEST(Constraints, DetectEachViolation) {
  std::mt19937 rng(2);
  const Model model = test::experiment_model();
  SystemState z = test::random_manifold_state(model, rng);
  z.p_vehicle(1) += 0.01 * z.n().cross(test::random_unit(rng)).normalized();
  const auto f = constraints<double>(model, z);
  EXPECT_NE(f(3), 0.0);  // |e2|^2 - l2^2
  EXPECT_LT(std::abs(f(2)), 1e-12);
  z = test::random_manifold_state(model, rng);
  z.r(0) *= 1.1;
  EXPECT_NEAR(constraints<double>(model, z)(6), 0.21, 1e-12);
}

TEST(Constraints, AnalyticJacobianMatchesComplexStep) {
  std::mt19937 rng(3);
  const Model model = test::random_asymmetric_model(rng);
  for (int trial = 0; trial < 10; ++trial) {
    SystemState z = test::random_manifold_state(model, rng);
    z.x += 0.1 * Vector32::Random();  // off the manifold too
    using C = std::complex<double>;
    const auto f = [&](const Eigen::Matrix<C, 32, 1>& zc) { return constraints<C>(model, SystemStateT<C>(zc)); };
    Eigen::Matrix<double, 8, 32> numeric;
    for (int k = 0; k < 32; ++k) {
      Eigen::Matrix<C, 32, 1> zc = z.x.cast<C>();
      zc(k) += C(0.0, 1e-30);
      numeric.col(k) = f(zc).imag() / 1e-30;
    }
    EXPECT_LT((constraint_jacobian(model, z) - numeric).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Constraints, JacobianHasFullRankAtTheEquilibrium) {
  const Model model = test::experiment_model();
  SystemState z;
  z.n() = kE1;
  for (int i = 0; i < kVehicles; ++i) {
    z.p_vehicle(i) = model.d(i) * kE1 + model.l(i) * kE3;
    z.r(i) = kE3;
  }
  const ConstraintJacobian D = constraint_jacobian(model, z);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(D).rank(), 8);
}

}  // namespace
}  // namespace barsim
