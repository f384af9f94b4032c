// The equilibrium of the true closed loop: the plant's world driven by laws
// designed for a believed model ([control.believed]). Where the belief is
// wrong (a cable length, an attachment, a mass) the laws hold the bar at
// another pose than the setpoint's z_gamma (companion eq. 23); this finds it.
#pragma once

#include "core/analysis/closed_loop_field.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// The state z with Z^cl(z) = 0 (paper eq. 14 with the world's model and
/// the law's belief) on the constraint manifold f(z) = 0 (paper eq. 3),
/// found by Gauss-Newton on the stacked residual (Z^cl(z), f(z)) from
/// `guess`. Throws std::runtime_error, saying how far it got, when it does
/// not converge: the true loop then has no equilibrium near the believed one.
SystemState true_equilibrium(const Model& world, const ClosedLoopLaw& law, const SystemState& guess);

}  // namespace barsim
