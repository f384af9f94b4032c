// Both vehicles' controllers from what a scenario's [control] table says:
// designed from base gains (companion eqs. 85, 92a, 98, with ki_z
// compensated for the integral saturation, Remark 14) or given per vehicle,
// and the checks of the saturated law's bounds (companion eqs. 49-51).
#pragma once

#include <array>
#include <optional>

#include "core/control/control_law.hpp"
#include "core/control/gains.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

enum class GainMode { kDesigned, kExplicit };

/// The controllers' design as a scenario gives it.
struct ControllerDesign {
  GainMode mode = GainMode::kDesigned;
  BaseGains base;                                                  ///< the base gains (designed mode)
  VehicleGainsPair gains{};                                        ///< each vehicle's gains (explicit mode)
  SaturationLimits saturation;                                     ///< the same for both vehicles
  double bar_mass_estimate = 0.0;                                  ///< m_hat [kg]
  std::array<double, kVehicles> vehicle_mass_estimates{0.0, 0.0};  ///< [kg]
  std::array<bool, kVehicles> fully_actuated{false, false};        ///< actuation = "full"
};

/// What each vehicle's law uses: designed_controllers() in designed mode,
/// the given gains in explicit mode.
std::array<ControllerParameters, kVehicles> controllers_of(const Model& model, const ControllerDesign& design);

/// A vehicle whose input may deviate from its feedforward by as much as the
/// feedforward itself, so that its thrust could vanish.
struct InputBoundExcess {
  int vehicle = 0;           ///< 0 or 1
  double bound = 0.0;        ///< u_bar_j of companion eqs. 49-50 [N]
  double feedforward = 0.0;  ///< |u_hat_j| [N]
};

/// Companion eqs. 49-50: with every channel saturated, each vehicle's input
/// must stay bounded away from zero (|u_j - u_hat_j| <= u_bar_j < |u_hat_j|),
/// or the desired attitude u_j/|u_j| can become undefined. The first vehicle
/// for which it does not, or nothing (also when some channel is unbounded:
/// eq. 50 then gives no bound to check).
std::optional<InputBoundExcess> input_bound_excess(const Model& model,
                                                   const std::array<ControllerParameters, kVehicles>& c);

}  // namespace barsim
