// Gauss-Newton on (Z^cl(z), f(z)) = 0: paper eq. 14's closed-loop field and
// paper eq. 3's constraints, with the complex-step Jacobian of jacobian.hpp
// and the analytic f'(z).

#include "core/analysis/true_equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <stdexcept>

#include "core/analysis/jacobian.hpp"
#include "core/model/constraints.hpp"

namespace barsim {
namespace {

constexpr int kConstraints = 8;
constexpr int kRows = state_index::kFull + kConstraints;
constexpr int kMaxIterations = 30;
/// Converged when every field entry and constraint is below this (in their
/// SI units: m/s, m/s^2, rad/s^2, m^2 ...).
constexpr double kTolerance = 1e-11;

Eigen::Matrix<double, kRows, 1> residual(const Model& world, const ClosedLoopLaw& law, const SystemState& z) {
  Eigen::Matrix<double, kRows, 1> r;
  r.head<state_index::kFull>() = closed_loop_field<double>(world, law, z).x;
  r.tail<kConstraints>() = constraints<double>(world, z);
  return r;
}

}  // namespace

SystemState true_equilibrium(const Model& world, const ClosedLoopLaw& law, const SystemState& guess) {
  SystemState z = guess;
  double size = residual(world, law, z).cwiseAbs().maxCoeff();
  for (int iteration = 0; iteration < kMaxIterations && size > kTolerance; ++iteration) {
    Eigen::Matrix<double, kRows, state_index::kFull> J;
    J.topRows<state_index::kFull>() = closed_loop_jacobian(world, law, z);
    J.bottomRows<kConstraints>() = constraint_jacobian(world, z);
    // Least squares: the states no equation reads (r_j of a fully-actuated
    // vehicle, xi_j without integral action) get the minimum-norm step.
    z.x -= J.completeOrthogonalDecomposition().solve(residual(world, law, z));
    size = residual(world, law, z).cwiseAbs().maxCoeff();
  }
  if (!(size <= kTolerance)) {
    throw std::runtime_error(
        fmt::format("the true closed loop has no equilibrium near the believed one: after {} "
                    "Gauss-Newton iterations the field and constraints are still {:.3g} "
                    "(expected below {:.0e}); the belief ([control.believed]) is too far off",
                    kMaxIterations, size, kTolerance));
  }
  return z;
}

}  // namespace barsim
