// What a scenario file says (docs/scenario.md), read and checked by
// scenario_reader.hpp: the values a caller may change before the scenario
// is compiled (scenario.hpp), such as the duration (--duration) or a
// setpoint (barsim analyze --pitch-deg).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/control/controller_design.hpp"
#include "core/control/sensing.hpp"
#include "core/model/parameters.hpp"
#include "core/scenario/verdict_settings.hpp"
#include "core/sim/plant.hpp"
#include "core/sim/timeline.hpp"

namespace barsim {

struct SimulationSettings {
  double control_period = 0.01;  ///< h [s]
  int substeps = 1;              ///< RK4 sub-steps per control period
  double duration = 20.0;        ///< [s]
  int record_every = 1;          ///< write every n-th step to trajectory.csv
  CableSettings cables;          ///< [cables]: hybrid (slack and snap) or rigid, restitution
  std::uint64_t seed = 0;        ///< [scenario] seed (or --seed): every random stream's key (random_stream.hpp)
  std::array<SensingSettings, kVehicles> sensing{};  ///< [sensing] with each vehicle's own: what its law sees
  /// Some vehicle's sensor is not exact: trajectory.csv has the measured columns.
  bool sensed() const;
  std::int64_t steps() const;  ///< number of control periods in the run

  // The rotors and the air (docs/scenario.md, [[world.vehicle]], [world.bar], [wind]).
  std::array<ActuatorSettings, kVehicles> actuators;  ///< max_thrust, motor_time_constant
  DragSettings drag;                                  ///< the vehicles' drag, the bar's drag_per_length
  WindSettings wind;                                  ///< [wind]

  PlantSettings plant() const;
};

/// The initial state as the file describes it (before projection).
struct InitialCondition {
  Vector3 bar_position = Vector3::Zero();
  double bar_yaw = 0.0;    ///< [rad]
  double bar_pitch = 0.0;  ///< [rad]
  Vector3 bar_velocity = Vector3::Zero();
  Vector3 bar_angular_velocity = Vector3::Zero();
  std::array<Vector3, kVehicles> cable_direction{kE3, kE3};  ///< n_i, unit; default: the first setpoint's (eq. 23c)
  /// |p_i - (p + d_i n)| / l_i, in (0, 1]: below 1 the cable is slack at the start.
  std::array<double, kVehicles> cable_extent{1.0, 1.0};
  std::array<std::optional<Vector3>, kVehicles> vehicle_velocity;  ///< default: that of the attachment point
  std::array<Vector3, kVehicles> thrust_direction{kE3, kE3};       ///< r_i, unit; default: u_i,gamma / |u_i,gamma|
  std::array<double, kVehicles> integral{0.0, 0.0};                ///< xi_i [m s]
  /// Start each integrator at its equilibrium xi_i* (a steady hover after
  /// take-off) instead of `integral`.
  bool integrators_at_equilibrium = false;
};

struct ScenarioSpec {
  std::string source;  ///< file name, for messages
  std::string name;
  std::string description;
  Model model;     ///< the world: what the plant integrates
  Model believed;  ///< what the controllers are designed for and use ([control.believed]; the world by default)
  ControllerDesign control;
  SimulationSettings simulation;
  double analysis_lambda = 10.0;
  InitialCondition initial;
  std::vector<SetpointEvent> setpoints;  ///< sorted by time; the first at t = 0
  std::vector<DisturbanceEvent> disturbances;
  std::string digest;       ///< of the file's values (scenario_digest.hpp): two processes of a run compare theirs
  VerdictSettings verdict;  ///< the bands and window of summary.json's verdicts
};

/// [analysis] lambda within these [1/s].
inline constexpr double kMinLambda = 1e-3;
inline constexpr double kMaxLambda = 1e3;

/// Why the run would have more control steps than barsim allows (2e9), if it would.
std::optional<std::string> steps_problem(const SimulationSettings& simulation);

/// Sets [simulation] duration (--duration), with the checks of the file's
/// key; throws ScenarioError naming --duration.
void override_duration(ScenarioSpec& spec, double duration);

/// The largest seed ([scenario] seed, --seed): TOML's largest integer.
inline constexpr std::uint64_t kMaxSeed = 9'223'372'036'854'775'807ULL;

/// Sets the seed (--seed); throws ScenarioError naming --seed above kMaxSeed.
void override_seed(ScenarioSpec& spec, std::uint64_t seed);

}  // namespace barsim
