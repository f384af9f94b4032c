// The closed-loop vector field Z^cl(z) = Z(z, u^cl(z)) (paper eq. 14,
// companion eq. 52) on R^32, templated on the scalar for complex-step
// derivatives.
#pragma once

#include <array>

#include "core/control/control_law.hpp"
#include "core/model/parameters.hpp"
#include "core/model/vector_field.hpp"

namespace barsim {

/// Both vehicles' laws for one setpoint, and the model they were designed
/// for: the controllers' belief, which may differ from the plant's world
/// ([control.believed]).
struct ClosedLoopLaw {
  const Model* believed;
  std::array<ControllerParameters, kVehicles> controllers;
  std::array<VehicleTarget, kVehicles> targets;

  /// The believed model must outlive the law.
  ClosedLoopLaw(const Model& belief, const std::array<ControllerParameters, kVehicles>& c,
                const PoseSetpoint& setpoint);
  std::array<VehicleLoopParameters, kVehicles> loop_parameters() const;
};

/// The plant's model (the world) with the laws' inputs, which use the
/// model the laws believe in.
template <typename S>
SystemStateT<S> closed_loop_field(const Model& model, const ClosedLoopLaw& law, const SystemStateT<S>& z) {
  const MechanicalStateT<S> x = z.mechanical();
  std::array<Vec3<S>, kVehicles> u;
  for (int j = 0; j < kVehicles; ++j) {
    u[j] = control_input<S>(*law.believed, j, law.controllers[j], law.targets[j], x, z.xi(j));
  }
  return open_loop_field<S>(model, law.loop_parameters(), z, u);
}

}  // namespace barsim
