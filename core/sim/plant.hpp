// The physical world as a stepper: bar, two point-mass vehicles, cables,
// gravity and applied loads. It knows nothing of controllers: per step it
// receives the vehicles' forces (held over the step), integrates with RK4 and
// projects back onto the constraint manifold of the cables' mode. With
// hybrid cables it locates each switching event inside the step (a taut
// cable's tension crossing zero, a slack cable reaching its length),
// restarts the integration there, and still ends the step on the grid.
// Given the commanded thrusts, it passes them through the vehicles'
// actuators (a bound, a motor lag) first; the drag of the vehicles and the
// bar in the wind acts at every RK4 stage (all off by default).
#pragma once

#include <array>
#include <cstdint>

#include "core/model/drag.hpp"
#include "core/model/dynamics.hpp"
#include "core/model/parameters.hpp"
#include "core/sim/actuators.hpp"
#include "core/sim/cable_events.hpp"
#include "core/sim/projection.hpp"
#include "core/sim/wind.hpp"

namespace barsim {

struct PlantSettings {
  double step = 0.01;  ///< h [s], the sample period of the closed loop
  int substeps = 1;    ///< RK4 sub-steps per step (each followed by a projection)
  ProjectionSettings projection;
  CableSettings cables;
  std::uint64_t seed = 0;  ///< the key of the plant's random streams (random_stream.hpp)

  std::array<ActuatorSettings, kVehicles> actuators;  ///< each vehicle's thrust bound and motor lag
  DragSettings drag;                                  ///< the vehicles' and the bar's drag
  WindSettings wind;                                  ///< the air's velocity (acts through the drag)
};

/// What one step saw, for fault detection and statistics.
struct StepDiagnostics {
  std::array<double, kVehicles> min_tension{};  ///< smallest tension over the RK4 stages [N]
  int projection_iterations = 0;                ///< largest number of position iterations used
  CableStep cables;                             ///< the cables' modes at the step's end, their impulses and events
  bool slack_is_fault = false;                  ///< rigid cables: a tension at or below zero ends the run
  bool cables_chatter = false;  ///< more switching events in the step than it can hold (kMaxCableEvents)
};

class Plant {
 public:
  /// The model must outlive the plant. A cable is slack at the start when
  /// hybrid and its vehicle is inside its sphere (|e_i| < l_i); the initial
  /// state is projected onto the manifold of that mode.
  Plant(const Model& model, const PlantSettings& settings, const MechanicalState& initial);

  /// Advance from t_k to t_{k+1} with the loads held (and the drag, when
  /// configured, at every RK4 stage).
  const StepDiagnostics& step(const Loads& loads);
  /// The same with the vehicles' commanded thrusts (held) through their
  /// actuators, added to the disturbances: what barsim sim and the plant
  /// node call.
  const StepDiagnostics& step(const Loads& disturbance, const std::array<Vector3, kVehicles>& thrust);
  /// The force each vehicle's rotors applied over the last step (its
  /// average; the command itself without actuator limits) [N].
  const std::array<Vector3, kVehicles>& applied_thrust() const { return applied_thrust_; }
  /// The air's velocity over the last step (before the first: over the
  /// first) [m/s]; without drag the wind acts on nothing and is not advanced.
  const Vector3& air_velocity() const { return air_; }

  const MechanicalState& state() const { return x_; }
  std::int64_t step_index() const { return k_; }
  /// t_k = k h, computed, never accumulated.
  double time() const { return static_cast<double>(k_) * settings_.step; }
  const PlantSettings& settings() const { return settings_; }
  /// Tensions at the current state under the loads held over the previous
  /// step (0 for a slack cable); before the first step the vehicles are
  /// taken to hold u* (eq. 24).
  std::array<double, kVehicles> tensions() const;
  double residual() const;
  /// The cables' modes now and what happened to them in the last step
  /// (before the first step: the initial modes, no events).
  const CableStep& cables() const { return diagnostics_.cables; }

  /// The tensions an RK4 step saw at its four stages.
  struct StageTensions {
    std::array<double, kVehicles> first{};  ///< at its start
    std::array<double, kVehicles> min{};
    std::array<double, kVehicles> max{};
  };

 private:
  /// RK4 from x over dt in the current mode; writes its stages' tensions if asked.
  MechanicalState advanced(const MechanicalState& x, double dt, const Loads& loads, StageTensions* stages) const;
  /// The held loads plus the drag at y (call only with drag configured).
  Loads with_drag(const MechanicalState& y, const Loads& held) const;
  std::array<double, kVehicles> tensions_at(const MechanicalState& y, const Loads& held) const;
  void project(const CableModes& lengths_held);
  void note_tensions(const StageTensions& stages);
  // Hybrid cables (plant_cables.cpp).
  void hybrid_substep(double t0, double dt, const Loads& loads);
  bool switch_at_start(double t, const Loads& loads, const std::array<double, kVehicles>& tension);
  struct Crossing {
    double tau;
    int cable;
  };
  Crossing first_crossing(const MechanicalState& trial, double rest, const Loads& loads,
                          const StageTensions& stages) const;
  void go_slack(double t, int cable, const Loads& loads);
  void snap(double t, int cable, const Loads& loads);
  void settle_modes(double t, const CableModes& candidates, const Loads& loads);
  void record(const CableEvent& event);
  double length_excess(const MechanicalState& x, int i) const;

  const Model* model_;
  PlantSettings settings_;
  MechanicalState x_;
  CableModes taut_ = kBothTaut;
  std::int64_t k_ = 0;
  Loads previous_loads_;
  StepDiagnostics diagnostics_;
  Actuators actuators_;
  std::array<Vector3, kVehicles> applied_thrust_{Vector3::Zero(), Vector3::Zero()};
  bool drag_ = false;  ///< drag configured: evaluated at every stage
  Wind wind_;
  Vector3 air_ = Vector3::Zero();  ///< the air's velocity over the current step
};

}  // namespace barsim
