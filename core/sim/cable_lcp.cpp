// The 2x2 linear complementarity problem of the cables' switching instants:
// no equation of the papers, which keep both cables taut (Cottle, Pang and
// Stone, The Linear Complementarity Problem, section 1.1):
// for a P-matrix K, exactly one of the active sets gives lambda >= 0 and
// w = K lambda - q >= 0; with two unknowns, enumerating them is exact.

#include "core/sim/cable_lcp.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>
#include <string>

namespace barsim {
namespace {

/// w_i >= 0 for each cable that takes part and has lambda_i = 0 (up to
/// round-off relative to the size of the terms).
bool complementary(const CableLcp& p, const std::array<double, kVehicles>& lambda) {
  for (int i = 0; i < kVehicles; ++i) {
    if (!p.takes_part[i]) continue;
    if (lambda[i] < 0.0) return false;
    const double w = p.K[i][0] * lambda[0] + p.K[i][1] * lambda[1] - p.q[i];
    const double scale = std::abs(p.K[i][0] * lambda[0]) + std::abs(p.K[i][1] * lambda[1]) + std::abs(p.q[i]);
    if (w < -1e-12 * scale) return false;
  }
  return true;
}

std::string problem_text(const CableLcp& p, const char* what) {
  return fmt::format("the cables' complementarity problem K = [[{}, {}], [{}, {}]], q = [{}, {}] {}", p.K[0][0],
                     p.K[0][1], p.K[1][0], p.K[1][1], p.q[0], p.q[1], what);
}

}  // namespace

std::array<double, kVehicles> solve_cable_lcp(const CableLcp& p) {
  bool finite = true;
  for (int i = 0; i < kVehicles; ++i) {
    finite = finite && std::isfinite(p.q[i]) && std::isfinite(p.K[i][0]) && std::isfinite(p.K[i][1]);
  }
  if (!finite) throw std::runtime_error(problem_text(p, "has a non-finite entry: expected finite values"));
  const bool both = p.takes_part[0] && p.takes_part[1];
  if (both) {
    const double det = p.K[0][0] * p.K[1][1] - p.K[0][1] * p.K[1][0];
    const std::array<double, kVehicles> lambda{(p.K[1][1] * p.q[0] - p.K[0][1] * p.q[1]) / det,
                                               (p.K[0][0] * p.q[1] - p.K[1][0] * p.q[0]) / det};
    if (complementary(p, lambda)) return lambda;
  }
  for (int i = 0; i < kVehicles; ++i) {
    if (!p.takes_part[i]) continue;
    std::array<double, kVehicles> lambda{0.0, 0.0};
    lambda[i] = p.q[i] / p.K[i][i];
    if (complementary(p, lambda)) return lambda;
  }
  const std::array<double, kVehicles> none{0.0, 0.0};
  if (complementary(p, none)) return none;
  throw std::runtime_error(
      fmt::format("the cables' complementarity problem K = [[{}, {}], [{}, {}]], q = [{}, {}] has "
                  "no solution: expected K positive definite and finite values",
                  p.K[0][0], p.K[0][1], p.K[1][0], p.K[1][1], p.q[0], p.q[1]));
}

}  // namespace barsim
