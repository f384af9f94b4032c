#include "core/analysis/routh.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <random>

namespace barsim {
namespace {

bool hurwitz_by_eigenvalues(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().real().maxCoeff() < 0.0;
}

TEST(Routh, CompanionMatrixHasTheGivenCharacteristicPolynomial) {
  Eigen::VectorXd a(3);
  a << 6.0, 11.0, 6.0;  // (s + 1)(s + 2)(s + 3)
  const Eigen::MatrixXd c = companion_matrix(a);
  Eigen::VectorXd eig = Eigen::EigenSolver<Eigen::MatrixXd>(c).eigenvalues().real();
  std::sort(eig.data(), eig.data() + 3);
  EXPECT_NEAR(eig(0), -3.0, 1e-12);
  EXPECT_NEAR(eig(1), -2.0, 1e-12);
  EXPECT_NEAR(eig(2), -1.0, 1e-12);
  EXPECT_EQ(c(0, 1), 1.0);
  EXPECT_EQ(c(2, 0), -6.0);
  EXPECT_EQ(controllable_form_coefficients(c), a);
}

TEST(Routh, AgreesWithEigenvaluesForRandomPolynomials) {
  std::mt19937 rng(101);
  std::uniform_real_distribution<double> coefficient(-0.5, 6.0);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd a(1 + trial % 6);
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = coefficient(rng);
    EXPECT_EQ(routh_hurwitz(a).hurwitz, hurwitz_by_eigenvalues(companion_matrix(a))) << a.transpose();
  }
}

TEST(Routh, ThirdOrderCriterionOfEq15) {
  // C3((a0, a1, a2)) Hurwitz iff a0, a1, a2 > 0 and a0 < a1 a2.
  Eigen::VectorXd a(3);
  a << 1.99, 1.0, 2.0;
  EXPECT_TRUE(routh_hurwitz(a).hurwitz);
  a(0) = 2.01;
  EXPECT_FALSE(routh_hurwitz(a).hurwitz);
  EXPECT_EQ(routh_hurwitz(a).first_column.size(), 4u);
}

TEST(Routh, Gamma3AndGamma5AreHurwitzIffTheAttitudeGainIsLargeEnough) {
  // Companion eq. 57: q > 0 and f_d > k_p / k_d.
  std::mt19937 rng(102);
  std::uniform_real_distribution<double> positive(0.05, 5.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double q = positive(rng), fp = positive(rng), fd = positive(rng), kp = positive(rng), kd = positive(rng);
    if (std::abs(fd - kp / kd) < 1e-6) continue;
    const bool expected = fd > kp / kd;
    EXPECT_EQ(hurwitz_by_eigenvalues(gamma5(q, fp, fd, kp, kd)), expected);
    EXPECT_EQ(hurwitz_by_eigenvalues(gamma3(fp, fd, kp, kd)), expected);
  }
}

TEST(Routh, Gamma5HasTheCoefficientsOfCompanionEq56b) {
  // errata E7: a = f_d (f_p k_p, f_p k_d, k_p, k_d, 1) + f_p (1 + q) (0, 0, f_d, 1, 0).
  const double q = 0.3, fp = 7.0, fd = 4.0, kp = 1.0, kd = 1.5;
  const Eigen::VectorXd a = controllable_form_coefficients(gamma5(q, fp, fd, kp, kd));
  EXPECT_DOUBLE_EQ(a(0), fd * fp * kp);
  EXPECT_DOUBLE_EQ(a(1), fd * fp * kd);
  EXPECT_DOUBLE_EQ(a(2), fd * kp + fp * (1 + q) * fd);
  EXPECT_DOUBLE_EQ(a(3), fd * kd + fp * (1 + q));
  EXPECT_DOUBLE_EQ(a(4), fd);
}

}  // namespace
}  // namespace barsim
