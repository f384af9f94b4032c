// `barsim sim`'s loop: the plant and both vehicles' controllers stepped in
// lockstep with the scenario's timeline: no equation (it drives core/sim and
// core/control, which cite theirs).

#include "core/run/closed_loop.hpp"

namespace barsim {

ClosedLoopSimulation::ClosedLoopSimulation(const Scenario& scenario)
    : ClosedLoopSimulation(scenario, initial_state(scenario)) {}

ClosedLoopSimulation::ClosedLoopSimulation(const Scenario& scenario, const InitialState& start)
    : scenario_(&scenario),
      plant_(scenario.model, scenario.simulation.plant(), start.x),
      sensors_{VehicleSensor(scenario.simulation.sensing[0], 0, scenario.simulation.seed,
                             scenario.simulation.control_period),
               VehicleSensor(scenario.simulation.sensing[1], 1, scenario.simulation.seed,
                             scenario.simulation.control_period)},
      controllers_{VehicleController(scenario.believed, 0, scenario.control.vehicles[0]),
                   VehicleController(scenario.believed, 1, scenario.control.vehicles[1])} {
  for (int j = 0; j < kVehicles; ++j) controllers_[j].reset(start.r[j], start.xi[j]);
  for (const SetpointEvent& e : scenario.setpoints) setpoints_.add(e);
  for (const DisturbanceEvent& e : scenario.disturbances) disturbances_.add(e);
}

std::optional<PhysicsFault> ClosedLoopSimulation::run(const std::function<void(const StepRecord&)>& on_step,
                                                      const std::function<bool()>& stop,
                                                      const std::function<void(const AppliedEvent&)>& on_applied) {
  const double h = scenario_->simulation.control_period;
  const std::int64_t last = scenario_->simulation.steps();
  const auto applied = [&](const char* kind, std::uint32_t sequence, std::int64_t k, const char* by) {
    if (on_applied) on_applied(AppliedEvent{kind, sequence, k, by, "in-process"});
  };
  for (std::int64_t k = 0;; ++k) {
    if (const auto event = setpoints_.due(k, h)) {
      for (VehicleController& c : controllers_) c.set_setpoint(event->setpoint);
      applied("setpoint", event->sequence, k, "agent 1");
      applied("setpoint", event->sequence, k, "agent 2");
    }
    // The cables' modes now and what happened to them in the step that ended
    // now: at k = 0 the initial modes, no events.
    StepRecord record{k, plant_.time(), plant_.state(), {}, plant_.tensions(), plant_.residual(), plant_.cables()};
    for (int j = 0; j < kVehicles; ++j) record.command[j] = controllers_[j].update(sensors_[j].measure(record.x, k), h);
    on_step(record);
    if (k == last || (stop && stop())) return std::nullopt;
    for (const std::uint32_t sequence : disturbances_.starting(k, h)) applied("disturbance", sequence, k, "plant");
    const Loads disturbance = disturbances_.over_step(k, h, record.x.n());
    const StepDiagnostics& d = plant_.step(disturbance, {record.command[0].thrust, record.command[1].thrust});
    if (auto fault = check_physics(plant_.state(), d, plant_.time())) return fault;
  }
}

}  // namespace barsim
