#include "core/analysis/eigenvalue_matching.hpp"

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <random>

namespace barsim {
namespace {

TEST(EigenvalueMatching, IgnoresOrder) {
  std::mt19937 rng(131);
  std::normal_distribution<double> n(0.0, 3.0);
  EigenvalueList a;
  for (int k = 0; k < 20; ++k) a.emplace_back(n(rng), n(rng));
  EigenvalueList b = a;
  std::shuffle(b.begin(), b.end(), rng);
  EXPECT_EQ(max_matched_difference(a, b), 0.0);
}

TEST(EigenvalueMatching, ReportsTheWorstPair) {
  EigenvalueList a{{-1, 0}, {-2, 1}, {-2, -1}, {-10, 0}};
  EigenvalueList b{{-10, 0}, {-2, -1}, {-2, 1.001}, {-1, 0}};
  EXPECT_NEAR(max_matched_difference(a, b), 0.001 / std::abs(std::complex<double>(-2, 1.001)), 1e-12);
}

TEST(EigenvalueMatching, RepeatedValuesAreCountedWithMultiplicity) {
  EigenvalueList a{{-10, 0}, {-10, 0}, {-1, 0}};
  EigenvalueList b{{-10, 0}, {-1, 0}, {-1, 0}};
  EXPECT_GT(max_matched_difference(a, b), 0.5);
  EXPECT_THROW(max_matched_difference(a, EigenvalueList{{-1, 0}}), std::invalid_argument);
}

TEST(EigenvalueMatching, SortedEigenvaluesOfADiagonalMatrix) {
  Eigen::MatrixXd m = Eigen::Vector3d(3.0, -1.0, 2.0).asDiagonal();
  const EigenvalueList e = sorted_eigenvalues(m);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0], std::complex<double>(-1.0, 0.0));
  EXPECT_EQ(e[2], std::complex<double>(3.0, 0.0));
}

}  // namespace
}  // namespace barsim
