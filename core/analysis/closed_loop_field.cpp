// The closed-loop field Z^cl(z) = Z(z, u^cl(z)) of paper (Pereira, Roque,
// Dimarogonas, ICRA 2018) eq. 14 and companion eq. 52: the laws of companion
// eq. 48 fed into the open-loop field of paper eqs. 5-7.

#include "core/analysis/closed_loop_field.hpp"

namespace barsim {

ClosedLoopLaw::ClosedLoopLaw(const Model& belief, const std::array<ControllerParameters, kVehicles>& c,
                             const PoseSetpoint& setpoint)
    : believed(&belief),
      controllers(c),
      targets{make_vehicle_target(belief, 0, setpoint, c[0]), make_vehicle_target(belief, 1, setpoint, c[1])} {}

std::array<VehicleLoopParameters, kVehicles> ClosedLoopLaw::loop_parameters() const {
  return {VehicleLoopParameters{controllers[0].gains.k_r, targets[0].p_target(2)},
          VehicleLoopParameters{controllers[1].gains.k_r, targets[1].p_target(2)}};
}

}  // namespace barsim
