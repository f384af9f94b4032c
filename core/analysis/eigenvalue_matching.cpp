// Pairing two sets of eigenvalues by an optimal assignment (Hungarian
// algorithm): no equation; it checks eig(A) = {-lambda} united with the blocks'
// eigenvalues, the statement of paper (Pereira, Roque, Dimarogonas, ICRA 2018)
// eq. 23.

#include "core/analysis/eigenvalue_matching.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/analysis/jacobian.hpp"

namespace barsim {
namespace {

/// Minimum-cost perfect assignment (Hungarian algorithm, O(n^3)).
std::vector<int> assign(const std::vector<std::vector<double>>& cost) {
  const int n = static_cast<int>(cost.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> p(n + 1, 0), way(n + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<bool> used(n + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_column(n);
  for (int j = 1; j <= n; ++j) row_to_column[p[j] - 1] = j - 1;
  return row_to_column;
}

double relative_difference(std::complex<double> a, std::complex<double> b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

}  // namespace

double max_matched_difference(const EigenvalueList& a, const EigenvalueList& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("max_matched_difference: expected two lists of the same size");
  }
  std::vector<std::vector<double>> cost(a.size(), std::vector<double>(b.size()));
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) cost[i][j] = relative_difference(a[i], b[j]);
  }
  const std::vector<int> match = assign(cost);
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, cost[i][static_cast<size_t>(match[i])]);
  return worst;
}

void sort_eigenvalues(EigenvalueList& values) {
  std::sort(values.begin(), values.end(),
            [](auto x, auto y) { return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag(); });
}

template <typename Matrix>
EigenvalueList sorted_eigenvalues(const Matrix& m) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(m), false);
  EigenvalueList out(solver.eigenvalues().begin(), solver.eigenvalues().end());
  sort_eigenvalues(out);
  return out;
}

template EigenvalueList sorted_eigenvalues<Eigen::MatrixXd>(const Eigen::MatrixXd&);
template EigenvalueList sorted_eigenvalues<Matrix32>(const Matrix32&);

}  // namespace barsim
