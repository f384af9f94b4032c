// The 2x2 linear complementarity problem that decides the cables at a
// switching instant: find lambda >= 0 with w = K lambda - q >= 0 and
// lambda' w = 0, over the cables that take part (the others keep lambda = 0
// and no condition). With K symmetric positive definite (companion eq. 13b's
// M is), the solution exists and is unique. Two uses:
//  - tensions: K = M, q = b of companion eq. 13; lambda are the tensions and
//    w / m the cables' length accelerations (a cable either pulls and holds
//    its length, or pulls with 0 and shortens);
//  - snaps: K the impulse-to-separation-speed map, q = (1 + e) s^-; lambda
//    are the impulses (Newton's restitution, jointly for both cables).
#pragma once

#include <array>

#include "core/model/parameters.hpp"

namespace barsim {

struct CableLcp {
  double K[kVehicles][kVehicles];
  std::array<double, kVehicles> q;
  std::array<bool, kVehicles> takes_part{true, true};
};

/// The solution lambda, found by trying the four active sets (both, one,
/// the other, none). Throws std::runtime_error if none fits (K not a
/// P-matrix, or a non-finite entry), naming K and q.
std::array<double, kVehicles> solve_cable_lcp(const CableLcp& problem);

}  // namespace barsim
