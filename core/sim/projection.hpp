// Projection of a mechanical state back onto the constraint manifold after an
// integration step: n'n = 1, n'w = 0 and the taut cables' lengths and length
// rates (a slack cable constrains nothing). Both projections are
// mass-weighted (the correction is a constraint impulse), so they leave the
// total linear momentum unchanged.
#pragma once

#include "core/model/dynamics.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

struct ProjectionSettings {
  int max_iterations = 6;    ///< Gauss-Newton iterations for the positions
  double tolerance = 1e-14;  ///< on |n'n - 1| and |e_i'e_i - l_i^2| / l_i^2
};

/// Moves (p, n, p1, p2) to the nearest point, in the mass metric
/// diag(m, J, m1, m2), where n'n = 1 and |p + d_i n - p_i| = l_i for each
/// taut cable i. Returns the number of iterations used.
int project_positions(const Model& model, MechanicalState& x, const ProjectionSettings& settings,
                      const CableModes& taut = kBothTaut);

/// Removes, in the same metric, the velocity components that violate
/// n'w = 0 and, for each taut cable, e_i'(v + d_i w x n - v_i) = 0 (exact:
/// the constraints are linear in the velocities).
void project_velocities(const Model& model, MechanicalState& x, const CableModes& taut = kBothTaut);

}  // namespace barsim
