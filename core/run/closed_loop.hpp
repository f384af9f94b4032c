// The whole closed loop in one process, no middleware (`barsim sim`): the
// plant and both vehicles' controllers stepped in lockstep at the control
// period, with the scenario's timeline. The distributed run drives the very
// same objects from DDS messages.
#pragma once

#include <functional>
#include <optional>

#include "core/control/sensor.hpp"
#include "core/model/parameters.hpp"
#include "core/run/step_record.hpp"
#include "core/scenario/scenario.hpp"
#include "core/sim/physics_check.hpp"

namespace barsim {

class ClosedLoopSimulation {
 public:
  /// The scenario must outlive the simulation.
  explicit ClosedLoopSimulation(const Scenario& scenario);

  /// Steps k = 0 .. N (N = scenario steps), calling on_step with every
  /// sample; the plant integrates steps 0 .. N-1. Stops early, after the
  /// last valid sample, on a physical fault (slack cable, divergence), which
  /// it returns, or after any sample for which stop() says so (an interrupt).
  /// on_applied hears of every event as the controllers and the plant apply
  /// it (by "agent 1", "agent 2", "plant", as in a distributed run).
  std::optional<PhysicsFault> run(const std::function<void(const StepRecord&)>& on_step,
                                  const std::function<bool()>& stop = {},
                                  const std::function<void(const AppliedEvent&)>& on_applied = {});

  const Plant& plant() const { return plant_; }

 private:
  ClosedLoopSimulation(const Scenario& scenario, const InitialState& start);

  const Scenario* scenario_;
  Plant plant_;
  std::array<VehicleSensor, kVehicles> sensors_;  ///< what each controller sees of the plant's state
  std::array<VehicleController, kVehicles> controllers_;
  SetpointSchedule setpoints_;
  DisturbanceSchedule disturbances_;
};

}  // namespace barsim
