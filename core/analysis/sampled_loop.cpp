// The sampled closed loop of paper (Pereira, Roque, Dimarogonas, ICRA 2018)
// eqs. 5-7 and companion eq. 48 linearised at an equilibrium (companion eq.
// 23): the plant's projected Jacobian (companion eq. 66) discretised with a
// zero-order hold, the onboard step of core/control/vehicle_controller.cpp
// differentiated, and a delay line for the measurement latency.

#include "core/analysis/sampled_loop.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/analysis/loop_states.hpp"
#include "core/analysis/true_equilibrium.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/model/attitude_loop.hpp"
#include "core/model/constraints.hpp"

namespace barsim {
namespace {

using Complex = std::complex<double>;
constexpr int kX = state_index::kMechanical;
constexpr int kInputs = kVehicles * 3;  // u_1, u_2 (or r_1, r_2, or the two thrusts)

/// Df(z) by complex step for f: C^n -> C^m (exact to round-off).
template <typename F>
Eigen::MatrixXd complex_step(F&& f, const Eigen::VectorXd& z) {
  constexpr double step = 1e-30;
  Eigen::MatrixXd D;
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    Eigen::VectorXcd zc = z.cast<Complex>();
    zc(k) += Complex(0.0, step);
    const Eigen::VectorXcd fz = f(zc);
    if (k == 0) D.resize(fz.size(), z.size());
    D.col(k) = fz.imag() / step;
  }
  return D;
}

/// The loads of LoadsT from the kLoadInputs entries of v.
LoadsT<Complex> loads_of(const Eigen::VectorXcd& v) {
  LoadsT<Complex> loads;
  loads.vehicle_force[0] = v.segment<3>(0);
  loads.vehicle_force[1] = v.segment<3>(3);
  loads.bar_force = v.segment<3>(6);
  loads.bar_torque = v.segment<3>(9);
  return loads;
}

/// The projected mechanical Jacobian (companion eq. 66 restricted to the 6
/// mechanical constraints) and its input matrix, discretised exactly under
/// a zero-order hold: exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, I]].
void discretise_plant(const Model& model, const std::array<Vector3, kVehicles>& thrust, SampledLoop& out) {
  Eigen::VectorXd v(kX + kLoadInputs);
  v << out.equilibrium.x.head<kX>(), thrust[0], thrust[1], Eigen::VectorXd::Zero(6);
  const Eigen::MatrixXd D = complex_step(
      [&](const Eigen::VectorXcd& vc) -> Eigen::VectorXcd {
        const MechanicalStateT<Complex> x(vc.head<kX>());
        return mechanical_derivative<Complex>(model, x, loads_of(vc.tail<kLoadInputs>())).x;
      },
      v);
  const Eigen::MatrixXd F = constraint_jacobian(model, out.equilibrium).topLeftCorner(6, kX);
  const Eigen::MatrixXd normal = F.transpose() * (F * F.transpose()).inverse() * F;
  const Eigen::MatrixXd tangent = Eigen::MatrixXd::Identity(kX, kX) - normal;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(kX + kLoadInputs, kX + kLoadInputs);
  M.topLeftCorner(kX, kX) = tangent * D.leftCols(kX) - out.lambda * normal;
  M.topRightCorner(kX, kLoadInputs) = tangent * D.rightCols(kLoadInputs);
  const Eigen::MatrixXd E = (M * out.period).exp();
  out.Phi = E.topLeftCorner(kX, kX);
  out.Gamma_thrust = E.block(0, kX, kX, 6);  // the thrusts enter as the vehicles' forces
  out.Gamma_loads = E.topRightCorner(kX, kLoadInputs);
}

/// K_x, K_xi of companion eq. 48 at the equilibrium by complex step.
void linearise_law(const ClosedLoopLaw& law, SampledLoop& out) {
  Eigen::VectorXd v(kX + kVehicles);
  v << out.equilibrium.x.head<kX>(), out.equilibrium.xi(0), out.equilibrium.xi(1);
  const Eigen::MatrixXd D = complex_step(
      [&](const Eigen::VectorXcd& vc) -> Eigen::VectorXcd {
        const MechanicalStateT<Complex> x(vc.head<kX>());
        Eigen::VectorXcd u(kInputs);
        for (int j = 0; j < kVehicles; ++j) {
          u.segment<3>(3 * j) =
              control_input<Complex>(*law.believed, j, law.controllers[j], law.targets[j], x, vc(kX + j));
        }
        return u;
      },
      v);
  out.K_x = D.leftCols(kX);
  out.K_xi = D.rightCols(kVehicles);
  out.heights = Eigen::MatrixXd::Zero(kVehicles, kX);
  for (int j = 0; j < kVehicles; ++j) out.heights(j, state_index::kPVehicle + 3 * j + 2) = 1.0;
}

/// Central differences of attitude_step (the code's exact step of paper eq.
/// 6) in r0 and u. The r-normal direction is given exp(-lambda h), as the
/// projection of companion eq. 66 gives r' r - 1 the decay -lambda.
void linearise_attitude(double k_r, const Vector3& r, const Vector3& u, const SampledLoop& loop, Matrix3& R_r,
                        Matrix3& R_u) {
  const double dr = 1e-6;
  const double du = 1e-6 * u.norm();
  const double h = loop.period;
  for (int a = 0; a < 3; ++a) {
    const Vector3 e = Vector3::Unit(a);
    R_r.col(a) = (attitude_step(k_r, r + dr * e, u, h) - attitude_step(k_r, r - dr * e, u, h)) / (2.0 * dr);
    R_u.col(a) = (attitude_step(k_r, r, u + du * e, h) - attitude_step(k_r, r, u - du * e, h)) / (2.0 * du);
  }
  const Matrix3 normal = r * r.transpose();
  R_r = R_r * (Matrix3::Identity() - normal) + std::exp(-loop.lambda * h) * normal;
}

/// The thrust u_bar = (u' r) r (companion eq. 30b) and the attitude step of
/// each vehicle, linearised; a fully-actuated vehicle applies u.
void linearise_onboard(const std::array<ControllerParameters, kVehicles>& controllers,
                       const std::array<Vector3, kVehicles>& u, SampledLoop& out) {
  out.T_u = out.T_r = out.R_r = out.R_u = Eigen::MatrixXd::Zero(kInputs, kInputs);
  for (int j = 0; j < kVehicles; ++j) {
    const int b = 3 * j;
    if (fully_actuated(controllers[j].gains)) {
      out.T_u.block<3, 3>(b, b).setIdentity();
      continue;  // r_j is not in the loop (loop_states.hpp)
    }
    const Vector3 r = out.equilibrium.r(j);
    out.T_u.block<3, 3>(b, b) = r * r.transpose();
    out.T_r.block<3, 3>(b, b) = u[j].dot(r) * Matrix3::Identity() + r * u[j].transpose();
    Matrix3 R_r, R_u;
    linearise_attitude(controllers[j].gains.k_r, r, u[j], out, R_r, R_u);
    out.R_r.block<3, 3>(b, b) = R_r;
    out.R_u.block<3, 3>(b, b) = R_u;
  }
}

/// How each vehicle's noise sources (kNoisePerVehicle) change the mechanical
/// state its law reads, to first order.
Eigen::MatrixXd noise_on_state(const SystemState& z, int j) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(kX, kNoisePerVehicle);
  S.block<3, 3>(state_index::kPVehicle + 3 * j, 0).setIdentity();
  S.block<3, 3>(state_index::kVVehicle + 3 * j, 3).setIdentity();
  S.block<3, 3>(state_index::kN, 6) = -skew<double>(z.n());  // phi x n
  S(state_index::kW + 2, 9) = 1.0;
  return S;
}

void linearise_noise(SampledLoop& out) {
  out.noise_to_measured = Eigen::MatrixXd::Zero(kMeasuredSignals, kNoiseInputs);
  for (int j = 0; j < kVehicles; ++j) {
    const Eigen::MatrixXd S = noise_on_state(out.equilibrium, j);
    out.noise_to_measured.block(3 * j, kNoisePerVehicle * j, 3, kNoisePerVehicle) = out.K_x.middleRows(3 * j, 3) * S;
    out.noise_to_measured.block(6 + j, kNoisePerVehicle * j, 1, kNoisePerVehicle) = out.heights.row(j) * S;
  }
}

}  // namespace

SampledLoop sampled_loop(const Model& model, const std::array<ControllerParameters, kVehicles>& controllers,
                         const PoseSetpoint& setpoint, double period, double lambda) {
  return sampled_loop(model, model, controllers, setpoint, period, lambda);
}

SampledLoop sampled_loop(const Model& model, const Model& believed,
                         const std::array<ControllerParameters, kVehicles>& controllers, const PoseSetpoint& setpoint,
                         double period, double lambda) {
  if (const auto problem = equilibrium_problem(model, setpoint)) throw std::invalid_argument(*problem);
  if (!(period > 0.0)) {
    throw std::invalid_argument(fmt::format("control period = {} s: expected a positive period", period));
  }
  SampledLoop out;
  out.period = period;
  out.lambda = lambda;
  out.states = loop_states(controllers);
  out.equilibrium = equilibrium_state(model, setpoint, equilibrium_integrators(model, controllers));
  const ClosedLoopLaw law(believed, controllers, setpoint);
  if (!(model.parameters() == believed.parameters())) out.equilibrium = true_equilibrium(model, law, out.equilibrium);
  std::array<Vector3, kVehicles> u, thrust;
  for (int j = 0; j < kVehicles; ++j) {
    const MechanicalState x = out.equilibrium.mechanical();
    u[j] = control_input(believed, j, controllers[j], law.targets[j], x, out.equilibrium.xi(j));
    thrust[j] = fully_actuated(controllers[j].gains) ? u[j] : thrust_from_input<double>(u[j], out.equilibrium.r(j));
  }
  discretise_plant(model, thrust, out);
  linearise_law(law, out);
  linearise_onboard(controllers, u, out);
  linearise_noise(out);
  return out;
}

DiscreteLoop discrete_loop(const SampledLoop& loop, int latency_steps) {
  if (latency_steps < 0) {
    throw std::invalid_argument(fmt::format("latency = {} steps: expected 0 or more", latency_steps));
  }
  const int L = latency_steps;
  const int q = kMeasuredSignals;
  const int n = state_index::kFull + q * L;
  const auto select = [&](int first, int rows) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(rows, n);
    S.middleCols(first, rows).setIdentity();
    return S;
  };
  const Eigen::MatrixXd Sx = select(0, kX), Sr = select(state_index::kR, kInputs),
                        Sxi = select(state_index::kXi, kVehicles);
  Eigen::MatrixXd C(q, kX);  // the measured signal of a mechanical state
  C << loop.K_x, loop.heights;
  const Eigen::MatrixXd Sq = L == 0 ? Eigen::MatrixXd(C * Sx) : select(state_index::kFull + q * (L - 1), q);

  // u_k = q_u + K_xi xi_k; thrust_k = T_u u_k + T_r r_k; xi_{k+1} = xi_k + h q_height.
  const Eigen::MatrixXd U = Sq.topRows(kInputs) + loop.K_xi * Sxi;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.middleRows(0, kX) = loop.Phi * Sx + loop.Gamma_thrust * (loop.T_u * U + loop.T_r * Sr);
  A.middleRows(state_index::kR, kInputs) = loop.R_r * Sr + loop.R_u * U;
  A.middleRows(state_index::kXi, kVehicles) = Sxi + loop.period * Sq.bottomRows(kVehicles);
  if (L > 0) A.middleRows(state_index::kFull, q) = C * Sx;
  for (int i = 1; i < L; ++i) A.block(state_index::kFull + q * i, state_index::kFull + q * (i - 1), q, q).setIdentity();

  // Noise enters the signal the law uses (white: delaying it changes no statistic).
  const Eigen::MatrixXd& N = loop.noise_to_measured;
  Eigen::MatrixXd B_noise = Eigen::MatrixXd::Zero(n, kNoiseInputs);
  B_noise.middleRows(0, kX) = loop.Gamma_thrust * loop.T_u * N.topRows(kInputs);
  B_noise.middleRows(state_index::kR, kInputs) = loop.R_u * N.topRows(kInputs);
  B_noise.middleRows(state_index::kXi, kVehicles) = loop.period * N.bottomRows(kVehicles);
  Eigen::MatrixXd B_loads = Eigen::MatrixXd::Zero(n, kLoadInputs);
  B_loads.middleRows(0, kX) = loop.Gamma_loads;

  // Keep the loop's states of paper eq. 1 and the whole delay line.
  std::vector<int> kept = loop.states;
  for (int i = state_index::kFull; i < n; ++i) kept.push_back(i);
  DiscreteLoop out;
  out.latency_steps = L;
  out.row.fill(-1);
  const auto m = static_cast<Eigen::Index>(kept.size());
  out.A.resize(m, m);
  out.B_loads.resize(m, kLoadInputs);
  out.B_noise.resize(m, kNoiseInputs);
  for (Eigen::Index i = 0; i < m; ++i) {
    const int k = kept[static_cast<size_t>(i)];
    if (k < state_index::kFull) out.row[static_cast<size_t>(k)] = static_cast<int>(i);
    for (Eigen::Index c = 0; c < m; ++c) out.A(i, c) = A(k, kept[static_cast<size_t>(c)]);
    out.B_loads.row(i) = B_loads.row(k);
    out.B_noise.row(i) = B_noise.row(k);
  }
  return out;
}

double spectral_radius(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error(fmt::format("the eigenvalues of the {}-state sampled loop did not converge", A.rows()));
  }
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace barsim
