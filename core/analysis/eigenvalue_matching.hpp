// Pairing two sets of eigenvalues one-to-one so that the worst relative
// difference is small (an optimal assignment, Hungarian algorithm).
#pragma once

#include <complex>
#include <vector>

namespace barsim {

using EigenvalueList = std::vector<std::complex<double>>;

/// Largest |a_k - b_pi(k)| / max(1, |b_pi(k)|) over the assignment pi that
/// minimises the sum of those relative differences. Sizes must match.
double max_matched_difference(const EigenvalueList& a, const EigenvalueList& b);

/// Sort by real part, then imaginary part.
void sort_eigenvalues(EigenvalueList& values);

/// Eigenvalues of a square matrix, sorted by real part, then imaginary part.
template <typename Matrix>
EigenvalueList sorted_eigenvalues(const Matrix& m);

}  // namespace barsim
