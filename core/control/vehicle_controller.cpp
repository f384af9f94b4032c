// One vehicle's onboard step: the law of companion eq. 48, the thrust u_bar_j =
// (u_j' r_j) r_j (companion eq. 30b, errata E1), the integrator of paper
// (Pereira, Roque, Dimarogonas, ICRA 2018) eq. 7 by forward Euler and the
// attitude loop of paper eq. 6 exactly.

#include "core/control/vehicle_controller.hpp"

#include "core/control/sensor.hpp"
#include "core/model/attitude_loop.hpp"
#include "core/model/dynamics.hpp"

namespace barsim {

VehicleController::VehicleController(const Model& model, int index, const ControllerParameters& parameters)
    : model_(&model),
      index_(index),
      parameters_(parameters),
      target_(make_vehicle_target(model, index, PoseSetpoint{}, parameters)) {}

void VehicleController::set_setpoint(const PoseSetpoint& setpoint) {
  target_ = make_vehicle_target(*model_, index_, setpoint, parameters_);
}

void VehicleController::reset(const Vector3& r, double xi) {
  r_ = r;
  xi_ = xi;
}

VehicleCommand VehicleController::update(const MechanicalState& x, double dt) {
  VehicleCommand command;
  command.u = control_input(*model_, index_, parameters_, target_, x, xi_, &command.saturated);
  if (fully_actuated(parameters_.gains)) {
    // An ideal attitude loop: the force applied is u_j, along r_j = u_j/|u_j|.
    r_ = command.u / command.u.norm();
    command.thrust = command.u;
  } else {
    command.thrust = thrust_from_input(command.u, r_);
  }
  command.r = r_;
  command.xi = xi_;
  command.measured = measurement_of(x, index_);
  xi_ += dt * (x.p_vehicle(index_)(2) - target_.p_target(2));
  if (!fully_actuated(parameters_.gains)) r_ = attitude_step(parameters_.gains.k_r, r_, command.u, dt);
  command.r_next = r_;
  command.xi_next = xi_;
  return command;
}

}  // namespace barsim
