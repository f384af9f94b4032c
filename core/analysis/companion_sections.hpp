// The blocks the companion predicts away from the paper's case, for
// symmetric, fully-actuated vehicles without integral action: Section VI-E
// (pitch theta*, F* = 0; similarity matrix of eq. 102, blocks of eq. 103) and
// Section VI-F (normal force F* = r m g / 2, theta* = 0; eqs. 105, 106),
// against the same blocks of P A P^-1 for the projected Jacobian A over the
// loop's 24 states (loop_states.hpp). Errata E11 gives the printed forms
// these read differently.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/jacobian.hpp"
#include "core/control/control_law.hpp"
#include "core/model/equilibrium.hpp"

namespace barsim {

/// One predicted block against the block of P A P^-1 it predicts.
struct BlockComparison {
  std::string name;      ///< "z", "theta-delta", "x", "y", "psi", "z-delta", "p-theta"
  std::string equation;  ///< e.g. "companion (103f)"
  /// false: the companion gives the block to leading order in r only
  /// (106b, 106c: "+ O(|r|)"), so the mismatch is O(|r|), not round-off.
  bool exact = true;
  Eigen::MatrixXd actual;
  Eigen::MatrixXd predicted;
  double mismatch = 0.0;  ///< max |actual - predicted| / max(1, max |predicted|)
};

struct SectionComparison {
  std::string section;  ///< "VI-E" or "VI-F"
  std::vector<BlockComparison> blocks;
  double max_exact_mismatch = 0.0;          ///< over the exact blocks
  double max_leading_order_mismatch = 0.0;  ///< over the O(|r|) blocks (0 in VI-E)
  /// Largest entry of P A P^-1 that the section says is zero: between the
  /// groups of motions and below them in the constraint rows.
  double structural_residual = 0.0;
  double constraint_block_residual = 0.0;  ///< max |T - (-lambda I)| over the 6x6 constraint block
};

/// Why neither section's prediction applies to these vehicles and this
/// setpoint (e.g. "vehicle 1 is under-actuated"), or nullopt when one does.
std::optional<std::string> companion_section_problem(const Model& model,
                                                     const std::array<ControllerParameters, kVehicles>& controllers,
                                                     const PoseSetpoint& setpoint);

/// The comparison of Section VI-E (F* = 0) or VI-F (theta* = 0) at the
/// setpoint's pitch and normal force, computed at p* = 0, yaw* = 0 (the
/// closed loop is invariant under translations and yaw rotations, companion
/// Remark 13, and the sections state their blocks there). Throws
/// std::invalid_argument with companion_section_problem's reason when
/// neither applies.
SectionComparison compare_with_companion_section(const Model& model,
                                                 const std::array<ControllerParameters, kVehicles>& controllers,
                                                 const PoseSetpoint& setpoint, double lambda);

}  // namespace barsim
