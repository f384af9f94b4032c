// The plant's step: RK4 over the mechanical part (Z_k, Z_d) of paper (Pereira,
// Roque, Dimarogonas, ICRA 2018) eq. 5 with the tensions of companion eq. 13
// (errata E2) for the taut cables, then the projection onto the constraints of
// paper eq. 3 that hold in the cables' mode; before the first step the
// vehicles hold u* of paper eq. 10. Hybrid cables switch in plant_cables.cpp.

#include "core/sim/plant.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/model/constraints.hpp"
#include "core/model/equilibrium.hpp"

namespace barsim {
namespace {

/// A hybrid cable starts slack when its vehicle is this much (relative)
/// inside its sphere.
constexpr double kSlackAtStart = 1e-9;

}  // namespace

Plant::Plant(const Model& model, const PlantSettings& settings, const MechanicalState& initial)
    : model_(&model), settings_(settings), x_(initial) {
  if (!(settings_.step > 0.0) || settings_.substeps < 1) {
    throw std::invalid_argument(
        fmt::format("plant step = {} s with {} substeps is invalid: expected step > 0 "
                    "and substeps >= 1",
                    settings_.step, settings_.substeps));
  }
  for (int i = 0; i < kVehicles; ++i) previous_loads_.vehicle_force[i] = equilibrium_input(model, i);
  if (settings_.cables.model == CableModel::kHybrid) {
    for (int i = 0; i < kVehicles; ++i) {
      taut_[i] = cable_vector(model, x_, i).norm() >= model.l(i) * (1.0 - kSlackAtStart);
    }
  }
  project_positions(model, x_, settings_.projection, taut_);
  project_velocities(model, x_, taut_);
  diagnostics_.cables.taut = taut_;
}

const StepDiagnostics& Plant::step(const Loads& loads) {
  diagnostics_ = StepDiagnostics{};
  diagnostics_.min_tension.fill(std::numeric_limits<double>::infinity());
  diagnostics_.slack_is_fault = settings_.cables.model == CableModel::kRigid;
  const double dt = settings_.step / settings_.substeps;
  for (int s = 0; s < settings_.substeps; ++s) {
    if (diagnostics_.slack_is_fault) {
      std::array<double, kVehicles> stage_tension{};
      x_ = advanced(x_, dt, loads, &stage_tension);
      note_tensions(stage_tension);
      project(taut_);
    } else {
      hybrid_substep(time() + s * dt, dt, loads);
    }
  }
  diagnostics_.cables.taut = taut_;
  previous_loads_ = loads;
  ++k_;
  return diagnostics_;
}

MechanicalState Plant::advanced(const MechanicalState& x, double dt, const Loads& loads,
                                std::array<double, kVehicles>* stage_tension,
                                std::array<double, kVehicles>* first_tension) const {
  std::array<double, kVehicles> T{};
  int stage = 0;
  const auto derivative = [&](const MechanicalState& y) {
    MechanicalState dy = mechanical_derivative(*model_, y, loads, &T, taut_);
    if (stage == 0 && first_tension != nullptr) *first_tension = T;
    if (stage_tension != nullptr) {
      for (int i = 0; i < kVehicles; ++i) (*stage_tension)[i] = stage == 0 ? T[i] : std::min((*stage_tension)[i], T[i]);
    }
    ++stage;
    return dy;
  };
  const MechanicalState k1 = derivative(x);
  const MechanicalState k2 = derivative(MechanicalState(x.x + 0.5 * dt * k1.x));
  const MechanicalState k3 = derivative(MechanicalState(x.x + 0.5 * dt * k2.x));
  const MechanicalState k4 = derivative(MechanicalState(x.x + dt * k3.x));
  return MechanicalState(x.x + dt / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x));
}

void Plant::project(const CableModes& lengths_held) {
  diagnostics_.projection_iterations =
      std::max(diagnostics_.projection_iterations, project_positions(*model_, x_, settings_.projection, lengths_held));
  project_velocities(*model_, x_, taut_);
}

void Plant::note_tensions(const std::array<double, kVehicles>& stage_tension) {
  for (int i = 0; i < kVehicles; ++i) {
    diagnostics_.min_tension[i] = std::min(diagnostics_.min_tension[i], stage_tension[i]);
  }
}

std::array<double, kVehicles> Plant::tensions() const { return cable_tensions(*model_, x_, previous_loads_, taut_); }

double Plant::residual() const { return constraint_residual(*model_, x_, taut_); }

}  // namespace barsim
