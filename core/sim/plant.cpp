// The plant's step: RK4 over the mechanical part (Z_k, Z_d) of paper (Pereira,
// Roque, Dimarogonas, ICRA 2018) eq. 5 with the tensions of companion eq. 13
// (errata E2) for the taut cables, then the projection onto the constraints of
// paper eq. 3 that hold in the cables' mode; before the first step the
// vehicles hold u* of paper eq. 10. Hybrid cables switch in plant_cables.cpp;
// the actuators, the drag and the wind (no equation of the papers) are in
// actuators.cpp, drag.cpp and wind.cpp.

#include "core/sim/plant.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/model/constraints.hpp"
#include "core/model/equilibrium.hpp"
#include "core/sim/timeline.hpp"

namespace barsim {
namespace {

/// A hybrid cable starts slack when its vehicle is this much (relative)
/// inside its sphere.
constexpr double kSlackAtStart = 1e-9;

const PlantSettings& checked(const PlantSettings& settings) {
  if (!(settings.step > 0.0) || settings.substeps < 1) {
    throw std::invalid_argument(
        fmt::format("plant step = {} s with {} substeps is invalid: expected step > 0 "
                    "and substeps >= 1",
                    settings.step, settings.substeps));
  }
  return settings;
}

}  // namespace

Plant::Plant(const Model& model, const PlantSettings& settings, const MechanicalState& initial)
    : model_(&model),
      settings_(checked(settings)),
      x_(initial),
      actuators_(settings.actuators, settings.step),
      drag_(settings.drag.configured()),
      wind_(settings.wind, settings.step, settings.seed),
      air_(wind_.air_velocity()) {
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

const StepDiagnostics& Plant::step(const Loads& disturbance, const std::array<Vector3, kVehicles>& thrust) {
  applied_thrust_ = actuators_.configured() ? actuators_.apply(thrust) : thrust;
  return step(with_thrust(disturbance, applied_thrust_));
}

const StepDiagnostics& Plant::step(const Loads& loads) {
  // The wind of t_k, held over the step (it acts only through the drag).
  if (drag_) air_ = wind_.air_velocity();
  // Field by field: the events' slots past event_count are never read.
  diagnostics_.min_tension.fill(std::numeric_limits<double>::infinity());
  diagnostics_.projection_iterations = 0;
  diagnostics_.cables.impulse = {};
  diagnostics_.cables.event_count = 0;
  diagnostics_.slack_is_fault = settings_.cables.model == CableModel::kRigid;
  diagnostics_.cables_chatter = false;
  const double dt = settings_.step / settings_.substeps;
  for (int s = 0; s < settings_.substeps; ++s) {
    if (diagnostics_.slack_is_fault) {
      StageTensions stages;
      x_ = advanced(x_, dt, loads, &stages);
      note_tensions(stages);
      project(taut_);
    } else {
      hybrid_substep(time() + s * dt, dt, loads);
    }
  }
  diagnostics_.cables.taut = taut_;
  previous_loads_ = loads;
  ++k_;
  if (drag_) wind_.advance();
  return diagnostics_;
}

MechanicalState Plant::advanced(const MechanicalState& x, double dt, const Loads& loads, StageTensions* stages) const {
  std::array<double, kVehicles> T{};
  bool first = true;
  const auto derivative = [&](const MechanicalState& y) {
    MechanicalState dy = drag_ ? mechanical_derivative(*model_, y, with_drag(y, loads), &T, taut_)
                               : mechanical_derivative(*model_, y, loads, &T, taut_);
    if (stages != nullptr) {
      if (first) stages->first = stages->min = stages->max = T;
      for (int i = 0; i < kVehicles; ++i) {
        stages->min[i] = std::min(stages->min[i], T[i]);
        stages->max[i] = std::max(stages->max[i], T[i]);
      }
    }
    first = false;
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

void Plant::note_tensions(const StageTensions& stages) {
  for (int i = 0; i < kVehicles; ++i)
    diagnostics_.min_tension[i] = std::min(diagnostics_.min_tension[i], stages.min[i]);
}

Loads Plant::with_drag(const MechanicalState& y, const Loads& held) const {
  Loads loads = held;
  add_drag(settings_.drag, y, air_, loads);
  return loads;
}

std::array<double, kVehicles> Plant::tensions_at(const MechanicalState& y, const Loads& held) const {
  return drag_ ? cable_tensions(*model_, y, with_drag(y, held), taut_) : cable_tensions(*model_, y, held, taut_);
}

std::array<double, kVehicles> Plant::tensions() const { return tensions_at(x_, previous_loads_); }

double Plant::residual() const { return constraint_residual(*model_, x_, taut_); }

}  // namespace barsim
