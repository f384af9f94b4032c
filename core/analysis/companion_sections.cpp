// The companion's Sections VI-E and VI-F for the symmetric system of companion
// eq. 73: the rows of companion eqs. 102 and 105, the blocks of companion eqs.
// 103 and 106 (errata E11), the normal force of companion eq. 104, compared
// with the projected Jacobian.

#include "core/analysis/companion_sections.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/analysis/loop_states.hpp"
#include "core/analysis/predicted_blocks.hpp"
#include "core/analysis/routh.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/model/constraints.hpp"

namespace barsim {
namespace {

constexpr int kStates = state_index::kMechanical;  // the 24 states of Sections VI-E, VI-F
using Matrix24 = Eigen::Matrix<double, kStates, kStates>;
using Row24 = Eigen::Matrix<double, 1, kStates>;

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

/// The symmetric system of companion eq. 73: equal vehicles and cables,
/// d1 = -d2, equal gains, no yaw gains.
std::optional<std::string> asymmetry_problem(const Model& model, const std::array<ControllerParameters, 2>& c) {
  if (!same(model.m_vehicle(0), model.m_vehicle(1))) return "the vehicles' masses differ";
  if (!same(model.l(0), model.l(1))) return "the cables' lengths differ";
  if (!same(model.d(0), -model.d(1))) return "the attachments are not d1 = -d2";
  const VehicleGains &a = c[0].gains, &b = c[1].gains;
  for (auto [x, y] : {std::pair{a.kp_x, b.kp_x},
                      {a.kd_x, b.kd_x},
                      {a.kp_y, b.kp_y},
                      {a.kd_y, b.kd_y},
                      {a.kp_z, b.kp_z},
                      {a.kd_z, b.kd_z}}) {
    if (!same(x, y)) return "the vehicles' gains differ";
  }
  if (a.kp_psi != 0.0 || a.kd_psi != 0.0 || b.kp_psi != 0.0 || b.kd_psi != 0.0) return "the yaw gains are not 0";
  return std::nullopt;
}

Row24 unit(int k) {
  Row24 e = Row24::Zero();
  e(k) = 1.0;
  return e;
}

/// One group of rows of P: each seed row nu' followed by nu' A, ..., nu' A^(order-1) (errata E9: rows).
struct Seed {
  Row24 row;
  int order;
};

/// The physical constants of the symmetric system (companion eq. 73).
struct Symmetric {
  double M, m, J, d, l, g;
  explicit Symmetric(const Model& model)
      : M(model.m_vehicle(0)), m(model.m()), J(model.J()), d(model.d(0)), l(model.l(0)), g(model.g()) {}
  double half_mass_ratio() const { return m / (2.0 * M); }  // m / (2M)
};

Eigen::MatrixXd direct_sum(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(a.rows() + b.rows(), a.cols() + b.cols());
  out.topLeftCorner(a.rows(), a.cols()) = a;
  out.bottomRightCorner(b.rows(), b.cols()) = b;
  return out;
}

struct Prediction {
  std::string name, equation;
  bool exact;
  Eigen::MatrixXd block;
};

/// Section VI-E, eq. 102 (rows) and eq. 103 (blocks), with errata E11.
std::pair<std::vector<Seed>, std::vector<Prediction>> pitch_section(const Symmetric& s, const VehicleGains& k,
                                                                    double theta) {
  const double q = s.half_mass_ratio();
  const double gamma_z = 1.0 / (1.0 + q);                                                               // (103b)
  const double gamma_theta = 1.0 / (1.0 + s.J / (s.d * s.d * s.m) * q / std::pow(std::cos(theta), 2));  // (103f)
  const double f_px = s.g / s.l * q;                                                                    // (103f)
  const double t = std::tan(theta);
  Eigen::MatrixXd theta_delta(4, 4);  // (103f)
  theta_delta << 0, 1, 0, 0,          //
      -gamma_theta * (k.kp_z + t * t * f_px), -gamma_theta * k.kd_z, -f_px / (2.0 * s.d) * gamma_theta * t, 0,  //
      0, 0, 0, 1,                                                                                               //
      -2.0 * s.d * t * f_px, 0, -(k.kp_x + f_px), -k.kd_x;
  const Row24 nu = unit(state_index::kPVehicle) - unit(state_index::kPVehicle + 3);  // e7 - e10
  std::vector<Seed> seeds{{unit(2), 2}, {unit(5), 2}, {nu, 2}, {unit(0), 4}, {unit(1), 4}, {unit(4), 4}};
  std::vector<Prediction> blocks{
      {"z", "companion (103b)", true, pd_block(gamma_z, k.kp_z, k.kd_z)},
      {"theta-delta", "companion (103f)", true, theta_delta},
      {"x", "companion (103c)", true, gamma4(q, s.g / s.l, k.kp_x, k.kd_x)},
      {"y", "companion (103d)", true, gamma4(q, s.g / s.l, k.kp_y, k.kd_y)},
      {"psi", "companion (103e)", true,
       gamma4(s.J / (s.d * s.d * s.m) * q, s.d * s.d * s.m / s.J * s.g / s.l, k.kp_y, k.kd_y)}};
  return {seeds, blocks};
}

/// Section VI-F, eq. 105 (rows) and eq. 106 (blocks), with errata E11.
std::pair<std::vector<Seed>, std::vector<Prediction>> normal_force_section(const Symmetric& s, const VehicleGains& k,
                                                                           double r) {
  const double q = s.half_mass_ratio();
  const double gamma_z = 1.0 / (1.0 + q);                                // (106b)
  const double gamma_theta = 1.0 / (1.0 + s.J / (s.d * s.d * s.m) * q);  // (106c)
  const double root = std::sqrt(1.0 + r * r);
  const double f_py = s.g / s.l * root;                        // (106d)
  const double delta = 1.0 + s.l / s.d * r / root;             // (106e)
  const double q_psi = s.J / (s.d * s.d * s.m) * q / delta;    // (106e)
  const double f_ppsi = s.d * s.d * s.m / s.J * delta * f_py;  // (106e)
  const Row24 nu = unit(state_index::kPVehicle) - unit(state_index::kPVehicle + 3);
  const Row24 p = unit(0) - s.J / (s.d * s.m) * r * unit(5);  // (105c): e1 - d J/(d^2 m) r e6
  std::vector<Seed> seeds{{unit(2), 2}, {nu, 2}, {p, 4}, {unit(5), 2}, {unit(1), 4}, {unit(4), 4}};
  std::vector<Prediction> blocks{
      {"z-delta", "companion (106b)", false,
       direct_sum(pd_block(gamma_z, k.kp_z, k.kd_z), pd_block(1.0, k.kp_x + s.g / s.l * q, k.kd_x))},
      {"p-theta", "companion (106c)", false,
       direct_sum(gamma4(q, s.g / s.l, k.kp_x, k.kd_x), pd_block(gamma_theta, k.kp_z, k.kd_z))},
      {"y", "companion (106d)", true, gamma4(q, f_py, k.kp_y, k.kd_y)},
      {"psi", "companion (106e)", true, gamma4_tilde((delta - 1.0) / delta, q_psi, f_ppsi, k.kp_y, k.kd_y)}};
  return {seeds, blocks};
}

}  // namespace

std::optional<std::string> companion_section_problem(const Model& model,
                                                     const std::array<ControllerParameters, kVehicles>& controllers,
                                                     const PoseSetpoint& setpoint) {
  for (int j = 0; j < kVehicles; ++j) {
    if (!fully_actuated(controllers[static_cast<size_t>(j)].gains)) {
      return fmt::format("vehicle {} is under-actuated", j + 1);
    }
    if (controllers[static_cast<size_t>(j)].gains.ki_z != 0.0) {
      return fmt::format("vehicle {} has integral action (ki_z != 0)", j + 1);
    }
  }
  if (auto problem = asymmetry_problem(model, controllers)) return *problem + " (not the symmetric system of eq. 73)";
  if (setpoint.pitch != 0.0 && setpoint.normal_force != 0.0) {
    return "pitch and normal force are both non-zero (\"left for future research\" in the companion)";
  }
  return std::nullopt;
}

SectionComparison compare_with_companion_section(const Model& model,
                                                 const std::array<ControllerParameters, kVehicles>& controllers,
                                                 const PoseSetpoint& setpoint, double lambda) {
  if (auto problem = companion_section_problem(model, controllers, setpoint)) throw std::invalid_argument(*problem);
  PoseSetpoint at_origin;
  at_origin.pitch = setpoint.pitch;
  at_origin.normal_force = setpoint.normal_force;
  const ClosedLoopLaw law(model, controllers, at_origin);
  const SystemState z = equilibrium_state(model, at_origin, equilibrium_integrators(model, controllers));
  const ConstraintJacobian F = constraint_jacobian(model, z);
  const Matrix24 A =
      restrict_to(projected_jacobian(closed_loop_jacobian(model, law, z), F, lambda), loop_states(controllers));

  const Symmetric s(model);
  const double r = setpoint.normal_force / (model.m() * model.g() / 2.0);  // companion eq. 104
  SectionComparison out;
  out.section = setpoint.normal_force == 0.0 ? "VI-E" : "VI-F";
  const auto [seeds, predictions] = out.section == "VI-E" ? pitch_section(s, controllers[0].gains, setpoint.pitch)
                                                          : normal_force_section(s, controllers[0].gains, r);
  Matrix24 P;
  int row = 0;
  for (const Seed& seed : seeds) {
    Row24 x = seed.row;
    for (int k = 0; k < seed.order; ++k, ++row) {
      P.row(row) = x;
      x = x * A;
    }
  }
  P.bottomRows<6>() = F.topRows<6>().leftCols<kStates>();  // P_perp' = Df(z_gamma)
  const Matrix24 T = P * A * P.inverse();

  // Each prediction covers consecutive rows; the groups of motions are the predictions.
  std::vector<int> group(kStates, static_cast<int>(predictions.size()));
  int offset = 0;
  for (size_t b = 0; b < predictions.size(); ++b) {
    const Prediction& p = predictions[b];
    const auto n = static_cast<int>(p.block.rows());
    BlockComparison c{p.name, p.equation, p.exact, T.block(offset, offset, n, n), p.block, 0.0};
    c.mismatch = block_mismatch(c.actual, c.predicted);
    double& worst = c.exact ? out.max_exact_mismatch : out.max_leading_order_mismatch;
    worst = std::max(worst, c.mismatch);
    for (int i = 0; i < n; ++i) group[static_cast<size_t>(offset + i)] = static_cast<int>(b);
    out.blocks.push_back(std::move(c));
    offset += n;
  }
  for (int i = 0; i < kStates; ++i) {
    for (int j = 0; j < offset; ++j) {
      if (group[static_cast<size_t>(i)] != group[static_cast<size_t>(j)]) {
        out.structural_residual = std::max(out.structural_residual, std::abs(T(i, j)));
      }
    }
  }
  out.constraint_block_residual =
      (T.bottomRightCorner<6, 6>() + lambda * Eigen::Matrix<double, 6, 6>::Identity()).cwiseAbs().maxCoeff();
  return out;
}

}  // namespace barsim
