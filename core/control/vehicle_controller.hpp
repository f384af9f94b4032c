// One vehicle's onboard stack as a plain class (the PX4 PositionControl
// shape): its law, its vertical integrator xi_j and its attitude inner loop
// r_j with its own gain k_r. No middleware; the agent node and the
// in-process simulation both drive it through update().
#pragma once

#include "core/control/control_law.hpp"
#include "core/control/gain_design.hpp"

namespace barsim {

/// What a vehicle sends to the plant for one step, and the onboard state it
/// was computed from.
struct VehicleCommand {
  Vector3 u = Vector3::Zero();       ///< desired force u_j [N]
  Vector3 thrust = Vector3::Zero();  ///< applied force u_bar_j = (u_j' r_j) r_j [N], held over the step
  Vector3 r = kE3;                   ///< thrust direction r_j at the start of the step
  double xi = 0.0;                   ///< integrator xi_j at the start of the step [m s]
  unsigned saturated = 0;            ///< SaturationChannel bits
  Vector3 r_next = kE3;              ///< thrust direction after the step
  double xi_next = 0.0;              ///< integrator after the step [m s]
};

class VehicleController {
 public:
  /// index is 0 for vehicle 1, 1 for vehicle 2. The model must outlive the controller.
  VehicleController(const Model& model, int index, const ControllerParameters& parameters);

  /// Takes effect at the next update().
  void set_setpoint(const PoseSetpoint& setpoint);
  /// Re-initialise the onboard state (start-up, or a restarted agent).
  void reset(const Vector3& r, double xi);

  /// Computes the command for the state x, then advances the integrator
  /// (forward Euler of paper eq. 7) and the attitude loop (exactly, eq. 6
  /// with u held) over dt.
  VehicleCommand update(const MechanicalState& x, double dt);

  int index() const { return index_; }
  const Vector3& r() const { return r_; }
  double xi() const { return xi_; }
  const ControllerParameters& parameters() const { return parameters_; }
  const VehicleTarget& target() const { return target_; }

 private:
  const Model* model_;
  int index_;
  ControllerParameters parameters_;
  VehicleTarget target_;
  Vector3 r_ = kE3;
  double xi_ = 0.0;
};

/// The integrator values at the closed-loop equilibrium (companion eq. 51,
/// with the integral sign of ERRATA 3): sat(ki_z xi_j*) = e3'(u_hat_j - u_j*)/m_j.
/// Unsaturated and with the vehicle's mass known this is ERRATA 4:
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
/// and ki_z compensated for the integral saturation.
std::array<ControllerParameters, 2> designed_controllers(const Model& model, const BaseGains& base,
                                                         const SaturationLimits& saturation, double bar_mass_estimate,
                                                         const std::array<double, 2>& vehicle_mass_estimates);

/// Divides each ki_z^j by alpha_j so that the linearised gains ki_z^j alpha_j
/// keep the vertical ratio of companion eq. 97 (otherwise a saturated
/// integral couples the vertical linear and angular motions).
void compensate_integral_saturation(const Model& model, std::array<ControllerParameters, 2>& c);

}  // namespace barsim
