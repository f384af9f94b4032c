// The modes of the projected Jacobian of paper (Pereira, Roque, Dimarogonas,
// ICRA 2018) eqs. 19-21: each eigenvalue's damping ratio and period, and the
// part of the state of paper eq. 1 its eigenvector moves most.

#include "core/analysis/closed_loop_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "core/model/state.hpp"

namespace barsim {
namespace {

using Vector3c = Eigen::Vector3cd;

/// What a mode's eigenvector v (over the 32 states of paper eq. 1) moves
/// most, every part as a displacement in metres: the bar's position along
/// its axis, across it horizontally and normal to both; its yaw and pitch
/// at the farther attachment; and the vehicles relative to their attachment
/// points (the cables swinging), split as the companion's motions split them:
/// both across the bar the same way (y) or opposite ways (psi), both along
/// it the same way (x) or opposite ways (delta). The largest names the mode,
/// with the second when it is at least half as large. A mode that moves none
/// of them lives in a vehicle's attitude loop r_j or its integrator xi_j.
std::string dominant_motion(const Model& model, const PoseSetpoint& setpoint, const Eigen::VectorXcd& v) {
  namespace si = state_index;
  const Vector3 n = bar_direction(setpoint.yaw, setpoint.pitch);
  const Vector3 across = kE3.cross(n).normalized();  // the bar is never vertical (|pitch| < 90 deg)
  const Vector3 normal = n.cross(across);
  const auto part = [&](int k) -> Vector3c { return v.segment<3>(k); };
  const auto on = [](const Vector3& axis, const Vector3c& d) { return axis.cast<std::complex<double>>().dot(d); };
  const double reach = std::max(std::abs(model.d(0)), std::abs(model.d(1)));
  const Vector3c dp = part(si::kP), dn = part(si::kN);
  const Vector3c swing1 = part(si::kPVehicle) - dp - model.d(0) * dn;
  const Vector3c swing2 = part(si::kPVehicle + 3) - dp - model.d(1) * dn;
  std::vector<std::pair<double, std::string>> moved{
      {std::abs(on(n, dp)), "bar along its axis"},
      {std::abs(on(across, dp)), "bar sideways"},
      {std::abs(on(normal, dp)), "bar up and down"},
      {reach * std::abs(on(across, dn)), "bar yaw"},
      {reach * std::abs(on(normal, dn)), "bar pitch"},
      {std::abs(on(across, swing1) + on(across, swing2)) / 2.0, "cables swinging sideways"},
      {std::abs(on(across, swing1) - on(across, swing2)) / 2.0, "cables swinging in yaw"},
      {std::abs(on(n, swing1) + on(n, swing2)) / 2.0, "cables swinging along the bar"},
      {std::abs(on(n, swing1) - on(n, swing2)) / 2.0, "cables swinging apart and together"}};
  std::sort(moved.begin(), moved.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (moved[0].first > 1e-6 * v.norm()) {
    return moved[1].first < 0.5 * moved[0].first ? moved[0].second : moved[0].second + " with " + moved[1].second;
  }
  std::array<std::pair<double, std::string>, 2 * kVehicles> onboard;
  for (int j = 0; j < kVehicles; ++j) {
    onboard[2 * j] = {part(si::kR + 3 * j).norm(), "vehicle " + std::to_string(j + 1) + "'s attitude loop"};
    onboard[2 * j + 1] = {std::abs(v(si::kXi + j)), "vehicle " + std::to_string(j + 1) + "'s integrator"};
  }
  return std::max_element(onboard.begin(), onboard.end())->second;
}

}  // namespace

std::vector<ClosedLoopMode> closed_loop_modes(const Model& model, const PoseSetpoint& setpoint,
                                              const Eigen::MatrixXd& A, const std::vector<int>& states) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A);
  std::vector<ClosedLoopMode> modes;
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    const std::complex<double> lambda = solver.eigenvalues()(k);
    if (lambda.imag() < 0.0) continue;  // its conjugate stands for the pair
    Eigen::VectorXcd v = Eigen::VectorXcd::Zero(state_index::kFull);
    for (size_t i = 0; i < states.size(); ++i) v(states[i]) = solver.eigenvectors()(static_cast<Eigen::Index>(i), k);
    ClosedLoopMode mode{lambda, -lambda.real() / std::abs(lambda), std::nullopt, dominant_motion(model, setpoint, v)};
    if (lambda.imag() > 0.0) mode.period = 2.0 * std::numbers::pi / lambda.imag();
    modes.push_back(std::move(mode));
  }
  std::sort(modes.begin(), modes.end(), [](const ClosedLoopMode& a, const ClosedLoopMode& b) {
    return std::pair(a.eigenvalue.real(), a.eigenvalue.imag()) < std::pair(b.eigenvalue.real(), b.eigenvalue.imag());
  });
  return modes;
}

const ClosedLoopMode& slowest_mode(const std::vector<ClosedLoopMode>& modes) { return modes.back(); }

double lowest_damping_ratio(const std::vector<ClosedLoopMode>& modes) {
  double lowest = 1.0;
  for (const ClosedLoopMode& m : modes) lowest = std::min(lowest, m.damping_ratio);
  return lowest;
}

}  // namespace barsim
