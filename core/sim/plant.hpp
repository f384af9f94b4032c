// The physical world as a stepper: bar, two point-mass vehicles, cables,
// gravity and applied loads. It knows nothing of controllers: per step it
// receives the vehicles' forces (held over the step), integrates with RK4 and
// projects back onto the constraint manifold.
#pragma once

#include <array>
#include <cstdint>

#include "core/model/dynamics.hpp"
#include "core/model/parameters.hpp"
#include "core/sim/cable_events.hpp"
#include "core/sim/projection.hpp"

namespace barsim {

struct PlantSettings {
  double step = 0.01;  ///< h [s], the sample period of the closed loop
  int substeps = 1;    ///< RK4 sub-steps per step (each followed by a projection)
  ProjectionSettings projection;
  CableSettings cables;
};

/// What one step saw, for fault detection and statistics.
struct StepDiagnostics {
  std::array<double, kVehicles> min_tension{};  ///< smallest tension over the RK4 stages [N]
  int projection_iterations = 0;                ///< largest number of position iterations used
  CableStep cables;                             ///< the cables' modes at the step's end, their impulses and events
};

class Plant {
 public:
  /// The model must outlive the plant. The initial state is projected onto
  /// the manifold.
  Plant(const Model& model, const PlantSettings& settings, const MechanicalState& initial);

  /// Advance from t_k to t_{k+1} with the loads held.
  const StepDiagnostics& step(const Loads& loads);

  const MechanicalState& state() const { return x_; }
  std::int64_t step_index() const { return k_; }
  /// t_k = k h, computed, never accumulated.
  double time() const { return static_cast<double>(k_) * settings_.step; }
  const PlantSettings& settings() const { return settings_; }
  /// Tensions at the current state under the loads held over the previous
  /// step; before the first step the vehicles are taken to hold u* (eq. 24).
  std::array<double, kVehicles> tensions() const;
  double residual() const;
  /// The cables' modes now and what happened to them in the last step
  /// (before the first step: the initial modes, no events).
  const CableStep& cables() const { return diagnostics_.cables; }

 private:
  void rk4(double dt, const Loads& loads);

  const Model* model_;
  PlantSettings settings_;
  MechanicalState x_;
  std::int64_t k_ = 0;
  Loads previous_loads_;
  StepDiagnostics diagnostics_;
};

}  // namespace barsim
