// The plant's step: RK4 over the mechanical part (Z_k, Z_d) of paper (Pereira,
// Roque, Dimarogonas, ICRA 2018) eq. 5 with the tensions of companion eq. 13
// (errata E2), then the projection onto the constraints of paper eq. 3; before
// the first step the vehicles hold u* of paper eq. 10.

#include "core/sim/plant.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/model/constraints.hpp"
#include "core/model/equilibrium.hpp"

namespace barsim {

Plant::Plant(const Model& model, const PlantSettings& settings, const MechanicalState& initial)
    : model_(&model), settings_(settings), x_(initial) {
  if (!(settings_.step > 0.0) || settings_.substeps < 1) {
    throw std::invalid_argument(
        fmt::format("plant step = {} s with {} substeps is invalid: expected step > 0 "
                    "and substeps >= 1",
                    settings_.step, settings_.substeps));
  }
  for (int i = 0; i < kVehicles; ++i) previous_loads_.vehicle_force[i] = equilibrium_input(model, i);
  project_positions(model, x_, settings_.projection);
  project_velocities(model, x_);
}

const StepDiagnostics& Plant::step(const Loads& loads) {
  diagnostics_ = StepDiagnostics{};
  diagnostics_.min_tension.fill(std::numeric_limits<double>::infinity());
  const double dt = settings_.step / settings_.substeps;
  for (int s = 0; s < settings_.substeps; ++s) {
    rk4(dt, loads);
    diagnostics_.projection_iterations =
        std::max(diagnostics_.projection_iterations, project_positions(*model_, x_, settings_.projection));
    project_velocities(*model_, x_);
  }
  previous_loads_ = loads;
  ++k_;
  return diagnostics_;
}

void Plant::rk4(double dt, const Loads& loads) {
  std::array<double, kVehicles> T{};
  const auto derivative = [&](const MechanicalState& x) {
    MechanicalState dx = mechanical_derivative(*model_, x, loads, &T);
    for (int i = 0; i < kVehicles; ++i) diagnostics_.min_tension[i] = std::min(diagnostics_.min_tension[i], T[i]);
    return dx;
  };
  const MechanicalState k1 = derivative(x_);
  const MechanicalState k2 = derivative(MechanicalState(x_.x + 0.5 * dt * k1.x));
  const MechanicalState k3 = derivative(MechanicalState(x_.x + 0.5 * dt * k2.x));
  const MechanicalState k4 = derivative(MechanicalState(x_.x + dt * k3.x));
  x_.x += dt / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
}

std::array<double, kVehicles> Plant::tensions() const { return cable_tensions(*model_, x_, previous_loads_); }

double Plant::residual() const { return constraint_residual(*model_, x_); }

}  // namespace barsim
