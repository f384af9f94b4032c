// Between the kit's public types (barsim/bridge.hpp: plain arrays, no DDS,
// no Eigen) and barsim's own, in one place. Every value is copied bit for
// bit, so barsim's law flown through the kit computes what it computed
// before (a lockstep run stays byte-identical to barsim sim).
#pragma once

#include <map>
#include <string>

#include "barsim/bridge.hpp"
#include "core/control/control_law.hpp"
#include "core/control/vehicle_controller.hpp"
#include "core/scenario/scenario.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::bridge {

Vector vector_of(const Vector3& v);
Vector3 vector3_of(const Vector& v);

/// The plant's sample as the law sees it (resume_from left empty).
State state_of(const dds::PlantSample& sample);
/// The same with the mechanical state x (the vehicle's measurement of it) for the sample's.
State state_of(const dds::PlantSample& sample, const MechanicalState& x);
Setpoint setpoint_of(const SetpointEvent& event);
/// Vehicle index (0-based) of the scenario read from scenario_path.
Vehicle vehicle_of(const Scenario& scenario, int index, const std::string& scenario_path);

/// The law's answer with its defaults filled in: u = thrust, r = thrust
/// / |thrust| (e3 for no thrust), next = {r, xi}.
VehicleCommand command_of(const Command& c);

/// What barsim/vehicle says of a law that gave `parameters` (by the
/// scenario's keys): NaN for a gain or estimate not given, +inf for a
/// saturation. Throws UsageError (exit status 2) on a key barsim does not know.
ControllerParameters described_parameters(const std::map<std::string, double>& parameters);

}  // namespace barsim::bridge
