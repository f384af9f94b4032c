// What the air and the rotors do in a scenario file: each [[world.vehicle]]
// entry's thrust bound, motor lag and drag, and the [wind] table
// (docs/scenario.md).
#pragma once

#include "core/model/drag.hpp"
#include "core/scenario/toml_reader.hpp"
#include "core/sim/actuators.hpp"
#include "core/sim/wind.hpp"

namespace barsim {

/// [wind] gust_length at least |velocity| control_period / this: a gust that
/// decorrelates within a hundredth of a step is white noise held over it,
/// and the exact sampling of its filter would overflow.
inline constexpr double kMaxStepsPerGustTime = 100.0;

struct VehicleAirframe {
  ActuatorSettings actuator;
  VehicleDrag drag;
};

/// max_thrust, motor_time_constant, drag and drag_model of one
/// [[world.vehicle]] entry (defaults when absent).
VehicleAirframe read_vehicle_airframe(TomlTable& vehicle);

/// The [wind] table (still air when absent); the control period bounds the
/// gusts' time scale (kMaxStepsPerGustTime). Throws ScenarioError naming the
/// key, its value and what was expected.
WindSettings read_wind(TomlTable& top, double control_period);

}  // namespace barsim
