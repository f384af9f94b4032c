// The states of the closed loop that the vehicles' and the bar's motion
// depends on. Two kinds of state are read by nothing else and are left out
// of the analysis: the thrust direction r_j of a fully-actuated vehicle (its
// attitude loop is ideal: the applied force is u_j whatever r_j is) and the
// integrator xi_j of a vehicle without integral action (ki_z^j = 0). The
// Jacobian is block triangular in them (their columns vanish in every other
// row, also after the projection of companion eq. 66, because f'(z) has no
// entry that joins r_j to another state), so dropping their rows and columns
// leaves exactly the eigenvalues of the rest.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/analysis/jacobian.hpp"
#include "core/control/control_law.hpp"

namespace barsim {

/// Indices into the 32 states of paper eq. 1, increasing: the 24 mechanical
/// states, r_j unless vehicle j is fully actuated, xi_j unless ki_z^j = 0.
std::vector<int> loop_states(const std::array<ControllerParameters, kVehicles>& controllers);

/// Whether every one of the 32 states is in the loop (under-actuated
/// vehicles, both with integral action: the case of companion Theorem 29).
bool all_states_in_loop(const std::array<ControllerParameters, kVehicles>& controllers);

/// A restricted to the given states (rows and columns).
Eigen::MatrixXd restrict_to(const Matrix32& A, const std::vector<int>& states);

}  // namespace barsim
