// The vertical integrators at the closed-loop equilibrium (companion eq. 51
// with the integral sign of errata E3), the slope of the integral
// saturation there (Remark 14), and both vehicles' designed controllers with
// ki_z compensated for it. The model's equilibrium (core/model/equilibrium.hpp)
// takes these integrator values.
#pragma once

#include <array>

#include "core/control/control_law.hpp"
#include "core/control/gains.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

/// e3'(u_hat_j - u_j*)/m_j [m/s^2]: what vehicle j's feedforward, with
/// these mass estimates, misses of the input that holds it at equilibrium;
/// sat(ki_z xi_j*) supplies it there (companion eq. 51).
double missing_acceleration(const Model& model, int j, double bar_mass_estimate, double vehicle_mass_estimate);

/// The integrator values at the closed-loop equilibrium (companion eq. 51,
/// with the integral sign of errata E3): sat(ki_z xi_j*) = e3'(u_hat_j - u_j*)/m_j.
/// Unsaturated and with the vehicle's mass known this is errata E4:
/// xi_j* = -g (m - m_hat) d_i / (m_j ki_z^j (d_i - d_j)). Throws when the
/// integral saturation is too small for an equilibrium to exist.
std::array<double, 2> equilibrium_integrators(const Model& model, const std::array<ControllerParameters, 2>& c);

/// alpha_j = sat'(sat^-1(e3'(u_hat_j - u_j*)/m_j)): the factor by which the
/// integral saturation scales ki_z^j in the linearisation at xi_j*
/// (companion Remark 14, eq. 53). It does not depend on ki_z. 1 when the
/// integral is unsaturated.
std::array<double, 2> integral_saturation_slopes(const Model& model, const std::array<ControllerParameters, 2>& c);

/// Both vehicles' controller parameters from base gains: the gains of
/// companion eqs. 85, 92a, 98, the saturation limits, the mass estimates,
/// and ki_z compensated for the integral saturation. A fully-actuated
/// vehicle gets k_r = kIdealAttitudeGain, and its 1/k_r terms of (85a),
/// (92a) vanish (the design relations assume one k_r: when only one vehicle
/// is fully actuated, the decoupling of Theorem 29 is not exact).
std::array<ControllerParameters, 2> designed_controllers(const Model& model, const BaseGains& base,
                                                         const SaturationLimits& saturation, double bar_mass_estimate,
                                                         const std::array<double, 2>& vehicle_mass_estimates,
                                                         const std::array<bool, 2>& fully_actuated = {false, false});

/// Divides each ki_z^j by alpha_j so that the linearised gains ki_z^j alpha_j
/// keep the vertical ratio of companion eq. 97 (otherwise a saturated
/// integral couples the vertical linear and angular motions).
void compensate_integral_saturation(const Model& model, std::array<ControllerParameters, 2>& c);

}  // namespace barsim
