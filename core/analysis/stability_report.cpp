// What `barsim analyze` reports: the conditions of companion Theorem 29
// (companion eqs. 88, 94, 100), the input bound of companion eqs. 49-50, the
// saturated integral's slope (companion eq. 53), and the predicted blocks
// (companion eqs. 87, 93, 99) against P A P^-1 (paper (Pereira, Roque,
// Dimarogonas, ICRA 2018) eqs. 22-23).

#include "core/analysis/stability_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/analysis/loop_states.hpp"
#include "core/analysis/routh.hpp"
#include "core/analysis/true_equilibrium.hpp"
#include "core/control/integral_equilibrium.hpp"

namespace barsim {
namespace {

/// Per-vehicle gains as the linearisation sees them: ki_z times the slope of
/// the integral saturation at xi* (companion eq. 53).
VehicleGainsPair linearised_gains(const Model& model, const std::array<ControllerParameters, kVehicles>& c) {
  VehicleGainsPair g{c[0].gains, c[1].gains};
  const std::array<double, kVehicles> alpha = integral_saturation_slopes(model, c);
  for (int j = 0; j < kVehicles; ++j) g[j].ki_z *= alpha[j];
  return g;
}

void add_input_bound_conditions(const Model& model, const std::array<ControllerParameters, kVehicles>& c,
                                std::vector<Condition>& out) {
  for (int j = 0; j < kVehicles; ++j) {
    if (!c[j].saturation.all_finite()) continue;
    const double bound = input_bound(model.m_vehicle(j), model.d(j), c[j].gains, c[j].saturation);
    const double feedforward = hover_input(model, j, c[j].bar_mass_estimate, c[j].vehicle_mass_estimate).norm();
    out.push_back(Condition{fmt::format("u_bar_{} < |u_hat_{}| (input bounded away from 0)", j + 1, j + 1),
                            "companion (49)-(50)", "bound", bound, feedforward, bound < feedforward, false, ""});
  }
}

/// The cables' tensions at a state of the true loop: the thrusts of its laws
/// in companion eq. 13.
std::array<double, kVehicles> true_tensions(const Model& world, const ClosedLoopLaw& law, const SystemState& z) {
  Loads loads;
  const auto vehicles = law.loop_parameters();
  for (int i = 0; i < kVehicles; ++i) {
    const Vector3 u =
        control_input<double>(*law.believed, i, law.controllers[i], law.targets[i], z.mechanical(), z.xi(i));
    loads.vehicle_force[i] = std::isinf(vehicles[i].k_r) ? u : thrust_from_input<double>(u, z.r(i));
  }
  return cable_tensions(world, z.mechanical(), loads);
}

/// Eigenvalues of the projected Jacobian over the states in the loop (all 32
/// in the case of Theorem 29).
EigenvalueList loop_eigenvalues(const Matrix32& A, const std::array<ControllerParameters, kVehicles>& controllers) {
  const std::vector<int> states = loop_states(controllers);
  if (states.size() == static_cast<size_t>(state_index::kFull)) return sorted_eigenvalues(A);
  return sorted_eigenvalues(restrict_to(A, states));
}

/// The blocks of companion eqs. 87, 93, 99 against P A P^-1 (paper eq. 22).
void compare_theorem_blocks(const Model& model, const Matrix32& A, const ConstraintJacobian& F, StabilityReport& r) {
  r.decomposition = decompose(model, A, F, r.lambda);

  r.predicted = predicted_blocks(r.constants, r.base);
  r.predicted_hurwitz = true;
  r.predicted_eigenvalues.assign(8, std::complex<double>(-r.lambda, 0.0));
  for (Motion motion : kMotions) {
    const size_t k = static_cast<size_t>(motion);
    const Eigen::MatrixXd& block = r.predicted[motion];
    r.block_eigenvalues[k] = sorted_eigenvalues(block);
    r.predicted_eigenvalues.insert(r.predicted_eigenvalues.end(), r.block_eigenvalues[k].begin(),
                                   r.block_eigenvalues[k].end());
    r.predicted_hurwitz = r.predicted_hurwitz && routh_hurwitz(controllable_form_coefficients(block)).hurwitz;
    r.max_block_mismatch = std::max(r.max_block_mismatch, block_mismatch(r.decomposition.block[k], block));
  }
  sort_eigenvalues(r.predicted_eigenvalues);
  r.max_eigenvalue_mismatch = max_matched_difference(r.jacobian_eigenvalues, r.predicted_eigenvalues);
}

}  // namespace

std::vector<Condition> stability_conditions(const Model& model,
                                            const std::array<ControllerParameters, kVehicles>& controllers) {
  std::vector<Condition> out =
      design_conditions(model, infer_base_gains(model, linearised_gains(model, controllers)).base);
  add_input_bound_conditions(model, controllers, out);
  return out;
}

StabilityReport analyze_stability(const Model& model, const std::array<ControllerParameters, kVehicles>& controllers,
                                  double lambda) {
  StabilityReport r;
  r.lambda = lambda;
  r.gains = {controllers[0].gains, controllers[1].gains};
  r.constants = motion_constants(model);
  r.asymmetry = asymmetry_report(model);
  r.xi_equilibrium = equilibrium_integrators(model, controllers);

  const InferredBaseGains inferred = infer_base_gains(model, linearised_gains(model, controllers));
  r.base = inferred.base;
  r.design_relation_residual = inferred.relation_residual;
  r.conditions = stability_conditions(model, controllers);

  const PoseSetpoint canonical{};
  const ClosedLoopLaw law(model, controllers, canonical);
  const SystemState z_star = equilibrium_state(model, canonical, r.xi_equilibrium);
  const Matrix32 DZ = closed_loop_jacobian(model, law, z_star);
  const Matrix32 DZ_fd = closed_loop_jacobian_fd(model, law, z_star);
  r.finite_difference_check = (DZ - DZ_fd).cwiseAbs().maxCoeff() / std::max(1.0, DZ.cwiseAbs().maxCoeff());

  const ConstraintJacobian F = constraint_jacobian(model, z_star);
  const Matrix32 A = projected_jacobian(DZ, F, lambda);
  r.jacobian_eigenvalues = loop_eigenvalues(A, controllers);
  r.theorem_blocks = all_states_in_loop(controllers);
  if (r.theorem_blocks) compare_theorem_blocks(model, A, F, r);
  r.max_real_part = r.jacobian_eigenvalues.back().real();  // sorted by real part
  r.hurwitz = r.max_real_part < 0.0;
  return r;
}

EquilibriumStability analyze_equilibrium(const Model& model,
                                         const std::array<ControllerParameters, kVehicles>& controllers,
                                         const PoseSetpoint& setpoint, double lambda, bool full_report) {
  return analyze_equilibrium(model, model, controllers, setpoint, lambda, full_report);
}

EquilibriumStability analyze_equilibrium(const Model& model, const Model& believed,
                                         const std::array<ControllerParameters, kVehicles>& controllers,
                                         const PoseSetpoint& setpoint, double lambda, bool full_report) {
  if (const auto problem = equilibrium_problem(model, setpoint)) throw std::invalid_argument(*problem);
  EquilibriumStability r;
  r.setpoint = setpoint;
  const ClosedLoopLaw law(believed, controllers, setpoint);
  // The integrators' equilibrium does not depend on pitch or normal force:
  // the feedforward's normal-force part is exact (companion footnote 10).
  SystemState z = equilibrium_state(model, setpoint, equilibrium_integrators(model, controllers));
  if (!(model.parameters() == believed.parameters())) {
    z = true_equilibrium(model, law, z);
    r.bar_offset = (z.p() - setpoint.p_W).norm();
    r.yaw_offset = std::remainder(std::atan2(z.n()(1), z.n()(0)) - setpoint.yaw, 2.0 * std::numbers::pi);
    r.tension = true_tensions(model, law, z);
  } else {
    for (int i = 0; i < kVehicles; ++i) r.tension[i] = equilibrium_cable(model, i, setpoint).tension;
  }
  r.equilibrium_residual = closed_loop_field<double>(model, law, z).x.cwiseAbs().maxCoeff();
  const Matrix32 DZ = closed_loop_jacobian(model, law, z);
  if (full_report) {
    const Matrix32 DZ_fd = closed_loop_jacobian_fd(model, law, z);
    r.finite_difference_check = (DZ - DZ_fd).cwiseAbs().maxCoeff() / std::max(1.0, DZ.cwiseAbs().maxCoeff());
  }
  const Matrix32 A = projected_jacobian(DZ, constraint_jacobian(model, z), lambda);
  r.jacobian_eigenvalues = loop_eigenvalues(A, controllers);
  r.max_real_part = r.jacobian_eigenvalues.back().real();
  r.hurwitz = r.max_real_part < 0.0;
  if (full_report) {
    const std::vector<int> states = loop_states(controllers);
    r.modes = closed_loop_modes(model, setpoint, restrict_to(A, states), states);
    if (auto problem = companion_section_problem(model, controllers, setpoint)) {
      r.companion_why_not = *problem;
    } else {
      r.companion = compare_with_companion_section(model, controllers, setpoint, lambda);
    }
  }
  return r;
}

}  // namespace barsim
