// Projects a mechanical state back onto the constraints of paper (Pereira,
// Roque, Dimarogonas, ICRA 2018) eq. 3: positions by mass-weighted Gauss-
// Newton, velocities by the mass-weighted linear projection.

#include "core/sim/projection.hpp"

#include <Eigen/LU>
#include <cmath>

#include "core/model/constraints.hpp"

namespace barsim {
namespace {

using Row12 = Eigen::Matrix<double, 1, 12>;
using Jacobian3x12 = Eigen::Matrix<double, 3, 12>;
using Vector12 = Eigen::Matrix<double, 12, 1>;

/// Inverse mass metric diag(1/m, 1/J, 1/m1, 1/m2), each repeated 3 times.
Vector12 inverse_weights(const Model& model) {
  Vector12 w;
  const double inv[4] = {1.0 / model.m(), 1.0 / model.J(), 1.0 / model.m_vehicle(0), 1.0 / model.m_vehicle(1)};
  for (int b = 0; b < 4; ++b) w.segment<3>(3 * b).setConstant(inv[b]);
  return w;
}

/// Minimal weighted correction: delta = -W^-1 G' (G W^-1 G')^-1 g.
Vector12 weighted_correction(const Jacobian3x12& G, const Eigen::Vector3d& violation, const Vector12& w_inv) {
  const Jacobian3x12 GW = G * w_inv.asDiagonal();
  const Eigen::Matrix3d gram = GW * G.transpose();
  return -GW.transpose() * gram.inverse() * violation;
}

}  // namespace

int project_positions(const Model& model, MechanicalState& x, const ProjectionSettings& settings) {
  const Vector12 w_inv = inverse_weights(model);
  for (int iteration = 0; iteration < settings.max_iterations; ++iteration) {
    Eigen::Vector3d g;
    Jacobian3x12 G = Jacobian3x12::Zero();
    g(0) = x.n().squaredNorm() - 1.0;
    G.block<1, 3>(0, 3) = 2.0 * x.n().transpose();
    double worst = std::abs(g(0));
    for (int i = 0; i < kVehicles; ++i) {
      const Vector3 e = cable_vector(model, x, i);
      g(1 + i) = e.squaredNorm() - model.l(i) * model.l(i);
      G.block<1, 3>(1 + i, 0) = 2.0 * e.transpose();
      G.block<1, 3>(1 + i, 3) = 2.0 * model.d(i) * e.transpose();
      G.block<1, 3>(1 + i, 6 + 3 * i) = -2.0 * e.transpose();
      worst = std::max(worst, std::abs(g(1 + i)) / (model.l(i) * model.l(i)));
    }
    if (worst <= settings.tolerance) return iteration;
    x.x.head<12>() += weighted_correction(G, g, w_inv);
  }
  return settings.max_iterations;
}

void project_velocities(const Model& model, MechanicalState& x) {
  const Vector12 w_inv = inverse_weights(model);
  const Vector3 n = x.n();
  Jacobian3x12 H = Jacobian3x12::Zero();
  H.block<1, 3>(0, 3) = n.transpose();
  for (int i = 0; i < kVehicles; ++i) {
    const Vector3 e = cable_vector(model, x, i);
    H.block<1, 3>(1 + i, 0) = e.transpose();
    H.block<1, 3>(1 + i, 3) = model.d(i) * cross<double>(n, e).transpose();
    H.block<1, 3>(1 + i, 6 + 3 * i) = -e.transpose();
  }
  const Vector12 velocities = x.x.tail<12>();
  x.x.tail<12>() += weighted_correction(H, H * velocities, w_inv);
}

}  // namespace barsim
