// One vehicle's onboard stack as a plain class (the PX4 PositionControl
// shape): its law, its vertical integrator xi_j and its attitude inner loop
// r_j with its own gain k_r. No middleware; the agent node and the
// in-process simulation both drive it through update().
#pragma once

#include "core/control/control_law.hpp"
#include "core/control/sensing.hpp"
#include "core/model/linalg.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// What a vehicle sends to the plant for one step, and the onboard state it
/// was computed from.
struct VehicleCommand {
  Vector3 u = Vector3::Zero();       ///< desired force u_j [N]
  Vector3 thrust = Vector3::Zero();  ///< applied force u_bar_j = (u_j' r_j) r_j [N] (u_j if fully actuated), held
  Vector3 r = kE3;                   ///< thrust direction r_j at the start of the step (u_j/|u_j| if fully actuated)
  double xi = 0.0;                   ///< integrator xi_j at the start of the step [m s]
  unsigned saturated = 0;            ///< SaturationChannel bits
  Vector3 r_next = kE3;              ///< thrust direction after the step
  double xi_next = 0.0;              ///< integrator after the step [m s]
  Measurement measured;              ///< what the law was given of the state (its sensor's measurement)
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
  /// with u held) over dt. A fully-actuated vehicle (k_r infinite) applies
  /// u itself, its thrust direction that of u.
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

}  // namespace barsim
