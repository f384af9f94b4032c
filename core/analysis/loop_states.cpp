// The states of paper eq. 1 (paper (Pereira, Roque, Dimarogonas, ICRA 2018))
// that the closed loop depends on, and the Jacobian restricted to them (block
// triangular after the projection of companion eq. 66).

#include "core/analysis/loop_states.hpp"

namespace barsim {

std::vector<int> loop_states(const std::array<ControllerParameters, kVehicles>& controllers) {
  std::vector<int> states;
  for (int k = 0; k < state_index::kMechanical; ++k) states.push_back(k);
  for (int j = 0; j < kVehicles; ++j) {
    if (fully_actuated(controllers[static_cast<size_t>(j)].gains)) continue;
    for (int a = 0; a < 3; ++a) states.push_back(state_index::kR + 3 * j + a);
  }
  for (int j = 0; j < kVehicles; ++j) {
    if (controllers[static_cast<size_t>(j)].gains.ki_z != 0.0) states.push_back(state_index::kXi + j);
  }
  return states;
}

bool all_states_in_loop(const std::array<ControllerParameters, kVehicles>& controllers) {
  return loop_states(controllers).size() == static_cast<size_t>(state_index::kFull);
}

Eigen::MatrixXd restrict_to(const Matrix32& A, const std::vector<int>& states) {
  const auto n = static_cast<Eigen::Index>(states.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < n; ++k) out(i, k) = A(states[static_cast<size_t>(i)], states[static_cast<size_t>(k)]);
  }
  return out;
}

}  // namespace barsim
