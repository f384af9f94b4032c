// A snap: a slack cable that reaches its length while its ends separate
// takes an impulse along itself that stops (or, with restitution, reverses)
// the separation. Impulses are internal: they pull the bar's attachment point
// towards the vehicle and the vehicle towards it, equal and opposite, so the
// total linear momentum is unchanged.
#pragma once

#include <array>

#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// s_i = e_i' rho_i / |e_i|: the rate at which cable i's chord lengthens [m/s]
/// (> 0: its ends separate).
double separation_speed(const Model& model, const MechanicalState& x, int i);

/// Applies an impulse [N s] along cable i: + along n_i on the bar at its
/// attachment point (linear and angular), - along n_i on the vehicle.
void apply_cable_impulse(const Model& model, MechanicalState& x, int i, double impulse);

/// Kinetic energy of the bar (translation, rotation) and the vehicles [J].
double kinetic_energy(const Model& model, const MechanicalState& x);

struct SnapSettings {
  double restitution = 0.0;        ///< e, 0 to 1
  double min_rebound_speed = 0.0;  ///< below it, a cable rebounds with e = 0 [m/s]
};

struct SnapOutcome {
  std::array<double, kVehicles> impulse{};            ///< [N s], >= 0
  std::array<double, kVehicles> separation_before{};  ///< s_i before the impulses [m/s]
  std::array<double, kVehicles> separation_after{};   ///< s_i after the impulses [m/s]
  double energy_lost = 0.0;                           ///< kinetic energy before minus after [J]
};

/// The impulses of the cables at their length (`at_length`) that solve
/// Newton's restitution law jointly (a 2x2 complementarity problem: each
/// impulse >= 0, and after it each cable separates no faster than -e times
/// its speed before), applied to x.
SnapOutcome resolve_snap(const Model& model, MechanicalState& x, const std::array<bool, kVehicles>& at_length,
                         const SnapSettings& settings);

}  // namespace barsim
