// Everything `barsim analyze` reports: the gains in use, the asymmetry
// reading, the theory's conditions, the predicted blocks against the
// projected Jacobian of the actual closed loop, and the coupling blocks.
#pragma once

#include <array>
#include <vector>

#include "core/analysis/closed_loop_modes.hpp"
#include "core/analysis/companion_sections.hpp"
#include "core/analysis/decomposition.hpp"
#include "core/analysis/eigenvalue_matching.hpp"
#include "core/control/gain_design.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

struct StabilityReport {
  VehicleGainsPair gains;  ///< the gains each vehicle's law uses
  /// Base gains the predicted blocks are built from: read off the vehicles'
  /// gains, with ki_z scaled by the integral saturation's slope at xi*
  /// (companion Remark 14).
  BaseGains base;
  double design_relation_residual = 0.0;  ///< 0 when the gains satisfy (85), (92a), (98)
  MotionConstants constants;
  AsymmetryReport asymmetry;
  std::vector<Condition> conditions;
  std::array<double, kVehicles> xi_equilibrium{};  ///< xi_j* (errata E4 / companion eq. 51)

  /// Whether the blocks of Theorem 29 (companion eqs. 87, 93, 99) apply:
  /// both vehicles under-actuated, both with integral action. Otherwise the
  /// fields from `predicted` to `max_block_mismatch` are left empty.
  bool theorem_blocks = false;
  PredictedBlocks predicted;
  std::array<EigenvalueList, 6> block_eigenvalues;  ///< indexed by Motion
  Decomposition decomposition;
  EigenvalueList jacobian_eigenvalues;   ///< of the projected Jacobian over the loop's states (32; loop_states.hpp)
  EigenvalueList predicted_eigenvalues;  ///< {-lambda x8} united with the blocks' (32)
  double max_eigenvalue_mismatch = 0.0;  ///< relative, after an optimal pairing
  double max_block_mismatch = 0.0;       ///< max |T_block - A_block| / max(1, |A_block|)
  double finite_difference_check = 0.0;  ///< max |DZ_cs - DZ_fd| / max(1, |DZ_cs|)
  double lambda = 0.0;
  bool hurwitz = false;  ///< every Jacobian eigenvalue has a negative real part
  double max_real_part = 0.0;
  bool predicted_hurwitz = false;  ///< every predicted block is Hurwitz (Routh)
};

/// Analyse the closed loop at the canonical equilibrium (p* = 0, n* = e1,
/// theta* = 0, F* = 0); by the invariance of companion eq. 28 (Remark 13)
/// the result holds for every setpoint with zero pitch and normal force.
StabilityReport analyze_stability(const Model& model, const std::array<ControllerParameters, kVehicles>& controllers,
                                  double lambda);

/// The closed loop linearised at the equilibrium z_gamma of one setpoint
/// (companion eq. 23), any pitch and normal force.
struct EquilibriumStability {
  PoseSetpoint setpoint;
  std::array<double, kVehicles> tension{};  ///< T_i at the equilibrium [N]
  /// max |Z^cl(z_gamma)|: 0 to round-off at a true equilibrium of the closed loop.
  double equilibrium_residual = 0.0;
  /// Where the true loop holds the bar off the setpoint when the laws'
  /// belief is not the world (true_equilibrium.hpp); zero otherwise. Both
  /// are the same for every setpoint of the same pitch and normal force.
  double bar_offset = 0.0;               ///< |p - p*| [m]
  double yaw_offset = 0.0;               ///< yaw(n) - psi* [rad], in (-pi, pi]
  double finite_difference_check = 0.0;  ///< max |DZ_cs - DZ_fd| / max(1, |DZ_cs|)
  EigenvalueList jacobian_eigenvalues;   ///< of the projected Jacobian over the loop's states
  bool hurwitz = false;
  double max_real_part = 0.0;
  std::vector<ClosedLoopMode> modes;  ///< the eigenvalues as modes (closed_loop_modes.hpp), slowest last
  /// The blocks of companion Section VI-E or VI-F, when one applies
  /// (companion_sections.hpp); otherwise why not, in companion_why_not.
  std::optional<SectionComparison> companion;
  std::string companion_why_not;
};

/// Throws std::invalid_argument when the setpoint has no equilibrium with
/// taut cables (equilibrium_problem). Without full_report, only the
/// eigenvalues are computed: finite_difference_check stays 0, modes and
/// companion empty (a stability map's points skip them).
EquilibriumStability analyze_equilibrium(const Model& model,
                                         const std::array<ControllerParameters, kVehicles>& controllers,
                                         const PoseSetpoint& setpoint, double lambda, bool full_report = true);

/// The true closed loop: the plant's world with laws designed for, and
/// running on, the believed model; linearised at its own equilibrium
/// (true_equilibrium.hpp) when the belief is not the world.
EquilibriumStability analyze_equilibrium(const Model& world, const Model& believed,
                                         const std::array<ControllerParameters, kVehicles>& controllers,
                                         const PoseSetpoint& setpoint, double lambda, bool full_report = true);

/// The theory's conditions for these controllers (companion (88), (94),
/// (100), the base gains' signs, Remark 24, and eq. 50 when saturated), as
/// analyze_stability reports them.
std::vector<Condition> stability_conditions(const Model& model,
                                            const std::array<ControllerParameters, kVehicles>& controllers);

}  // namespace barsim
