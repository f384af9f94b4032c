// Projects a mechanical state back onto the constraints of paper (Pereira,
// Roque, Dimarogonas, ICRA 2018) eq. 3 that hold in the cables' mode:
// positions by mass-weighted Gauss-Newton, velocities by the mass-weighted
// linear projection. Row 0 is the bar's unit direction; one row follows per
// taut cable.

#include "core/sim/projection.hpp"

#include <Eigen/LU>
#include <cmath>

#include "core/model/constraints.hpp"

namespace barsim {
namespace {

using Vector12 = Eigen::Matrix<double, 12, 1>;
template <int R>
using Jacobian = Eigen::Matrix<double, R, 12>;
template <int R>
using Violation = Eigen::Matrix<double, R, 1>;

/// Inverse mass metric diag(1/m, 1/J, 1/m1, 1/m2), each repeated 3 times.
Vector12 inverse_weights(const Model& model) {
  Vector12 w;
  const double inv[4] = {1.0 / model.m(), 1.0 / model.J(), 1.0 / model.m_vehicle(0), 1.0 / model.m_vehicle(1)};
  for (int b = 0; b < 4; ++b) w.segment<3>(3 * b).setConstant(inv[b]);
  return w;
}

/// Minimal weighted correction: delta = -W^-1 G' (G W^-1 G')^-1 g.
template <int R>
Vector12 weighted_correction(const Jacobian<R>& G, const Violation<R>& violation, const Vector12& w_inv) {
  const Jacobian<R> GW = G * w_inv.asDiagonal();
  const Eigen::Matrix<double, R, R> gram = GW * G.transpose();
  return -GW.transpose() * gram.inverse() * violation;
}

/// The taut cables' indices, in order, as the rows 1.. of the projection.
struct TautRows {
  int cable[kVehicles];
  int count = 0;
  explicit TautRows(const CableModes& taut) {
    for (int i = 0; i < kVehicles; ++i) {
      if (taut[i]) cable[count++] = i;
    }
  }
};

template <int R>
int project_positions_rows(const Model& model, MechanicalState& x, const ProjectionSettings& settings,
                           const TautRows& rows) {
  const Vector12 w_inv = inverse_weights(model);
  for (int iteration = 0; iteration < settings.max_iterations; ++iteration) {
    Violation<R> g;
    Jacobian<R> G = Jacobian<R>::Zero();
    g(0) = x.n().squaredNorm() - 1.0;
    G.template block<1, 3>(0, 3) = 2.0 * x.n().transpose();
    double worst = std::abs(g(0));
    for (int k = 0; k < R - 1; ++k) {
      const int i = R == kVehicles + 1 ? k : rows.cable[k];  // both taut: cable k is row 1 + k
      const Vector3 e = cable_vector(model, x, i);
      g(1 + k) = e.squaredNorm() - model.l(i) * model.l(i);
      G.template block<1, 3>(1 + k, 0) = 2.0 * e.transpose();
      G.template block<1, 3>(1 + k, 3) = 2.0 * model.d(i) * e.transpose();
      G.template block<1, 3>(1 + k, 6 + 3 * i) = -2.0 * e.transpose();
      worst = std::max(worst, std::abs(g(1 + k)) / (model.l(i) * model.l(i)));
    }
    if (worst <= settings.tolerance) return iteration;
    x.x.head<12>() += weighted_correction<R>(G, g, w_inv);
  }
  return settings.max_iterations;
}

template <int R>
void project_velocities_rows(const Model& model, MechanicalState& x, const TautRows& rows) {
  const Vector12 w_inv = inverse_weights(model);
  const Vector3 n = x.n();
  Jacobian<R> H = Jacobian<R>::Zero();
  H.template block<1, 3>(0, 3) = n.transpose();
  for (int k = 0; k < R - 1; ++k) {
    const int i = R == kVehicles + 1 ? k : rows.cable[k];
    const Vector3 e = cable_vector(model, x, i);
    H.template block<1, 3>(1 + k, 0) = e.transpose();
    H.template block<1, 3>(1 + k, 3) = model.d(i) * cross<double>(n, e).transpose();
    H.template block<1, 3>(1 + k, 6 + 3 * i) = -e.transpose();
  }
  const Vector12 velocities = x.x.tail<12>();
  x.x.tail<12>() += weighted_correction<R>(H, H * velocities, w_inv);
}

}  // namespace

int project_positions(const Model& model, MechanicalState& x, const ProjectionSettings& settings,
                      const CableModes& taut) {
  const TautRows rows(taut);
  switch (rows.count) {
    case 2:
      return project_positions_rows<3>(model, x, settings, rows);
    case 1:
      return project_positions_rows<2>(model, x, settings, rows);
    default:
      return project_positions_rows<1>(model, x, settings, rows);
  }
}

void project_velocities(const Model& model, MechanicalState& x, const CableModes& taut) {
  const TautRows rows(taut);
  switch (rows.count) {
    case 2:
      return project_velocities_rows<3>(model, x, rows);
    case 1:
      return project_velocities_rows<2>(model, x, rows);
    default:
      return project_velocities_rows<1>(model, x, rows);
  }
}

}  // namespace barsim
