// Reads a scenario file: it implements no equation (the defaults of
// [initial] are the first setpoint's equilibrium, companion eq. 23, from
// core/model/equilibrium.hpp).
#include "core/scenario/scenario_reader.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "core/model/equilibrium.hpp"
#include "core/model/units.hpp"
#include "core/scenario/air_reader.hpp"
#include "core/scenario/bar_reader.hpp"
#include "core/scenario/cable_reader.hpp"
#include "core/scenario/control_reader.hpp"
#include "core/scenario/scenario_digest.hpp"
#include "core/scenario/sensing_reader.hpp"
#include "core/scenario/timeline_reader.hpp"
#include "core/scenario/vehicle_entries.hpp"

namespace barsim {
namespace {

/// [simulation] control_period at least this [s] (with [verdict] window,
/// it bounds the summary's memory: verdict_settings.hpp).
constexpr double kMinControlPeriod = 1e-5;

/// What [world] says of the rotors and the drag, besides the model.
struct Airframes {
  std::array<ActuatorSettings, kVehicles> actuators;
  DragSettings drag;
  std::array<std::optional<TomlTable>, kVehicles> entry;  ///< each vehicle's [[world.vehicle]], for messages
};

/// A thrust bound must leave each setpoint's equilibrium thrust |u_i,gamma|
/// (companion eq. 22) within reach, or the vehicle cannot hold it.
void check_thrust_bounds(const Model& model, const Airframes& airframes, const std::vector<SetpointEvent>& setpoints) {
  for (int i = 0; i < kVehicles; ++i) {
    const double bound = airframes.actuators[i].max_thrust;
    for (const SetpointEvent& e : setpoints) {
      const double needed = equilibrium_input(model, i, e.setpoint).norm();
      if (needed < bound) continue;
      airframes.entry[i]->fail_value(
          "max_thrust", fmt::format("more than the {:.6g} N vehicle {} needs to hold setpoint {}'s equilibrium "
                                    "(companion eq. 22)",
                                    needed, i + 1, e.sequence));
    }
  }
}

VehicleParameters read_vehicle(TomlTable& t, const BarShape& bar, VehicleAirframe& airframe) {
  VehicleParameters v;
  v.id = static_cast<int>(t.integer("id", std::nullopt, 1, 2));
  v.mass = t.number("mass", std::nullopt, NumberRange::positive());
  v.cable_length = t.number("cable_length", std::nullopt, NumberRange::positive());
  v.attachment = read_attachment(t, bar, v.id - 1);
  airframe = read_vehicle_airframe(t);
  t.accept("sensing");  // read with [sensing] (sensing_reader.hpp), once the control period is known
  t.reject_unknown_keys();
  return v;
}

Model read_world(TomlTable& top, Airframes& airframes) {
  std::optional<TomlTable> world = top.table("world");
  if (!world) top.fail("world", "missing required table [world] (bar and vehicles)");
  ModelParameters p;
  p.g = world->number("g", 9.81, NumberRange::positive());
  std::optional<TomlTable> bar = world->table("bar");
  if (!bar) world->fail("bar", "missing required table [world.bar] (mass, inertia)");
  const BarShape shape = read_bar(*bar);
  p.bar = shape.parameters;
  airframes.drag.bar_per_length = shape.drag_per_length;
  airframes.drag.bar_length = shape.length.value_or(0.0);
  std::array<int, kVehicles> attachment_line{0, 0};
  for_each_vehicle_entry(*world, "vehicle", true, [&](int i, TomlTable& entry) {
    VehicleAirframe airframe;
    p.vehicle[i] = read_vehicle(entry, shape, airframe);
    airframes.actuators[i] = airframe.actuator;
    airframes.drag.vehicle[i] = airframe.drag;
    airframes.entry[i] = entry;
    attachment_line[i] = entry.line_of("attachment");
  });
  if (!(p.vehicle[0].attachment * p.vehicle[1].attachment < 0.0)) {
    world->fail("vehicle",
                fmt::format("attachments d1 = {} (line {}) and d2 = {} (line {}) are invalid: expected "
                            "non-zero values of opposite signs (companion Remark 3: otherwise one cable "
                            "is in compression at equilibrium)",
                            p.vehicle[0].attachment, attachment_line[0], p.vehicle[1].attachment, attachment_line[1]));
  }
  world->reject_unknown_keys();
  return Model(p);
}

SimulationSettings read_simulation(TomlTable& top) {
  SimulationSettings s;
  std::optional<TomlTable> t = top.table("simulation");
  if (!t) return s;
  s.control_period = t->number("control_period", s.control_period, NumberRange::between(kMinControlPeriod, 1.0));
  s.substeps = static_cast<int>(t->integer("substeps", s.substeps, 1, 1000));
  s.duration = t->number("duration", s.duration, {0.0, 1e7, false, true});
  s.record_every = static_cast<int>(t->integer("record_every", s.record_every, 1, 1'000'000));
  if (const std::optional<std::string> problem = steps_problem(s)) t->fail("duration", *problem);
  t->reject_unknown_keys();
  return s;
}

double read_analysis(TomlTable& top) {
  std::optional<TomlTable> t = top.table("analysis");
  if (!t) return 10.0;
  const double lambda = t->number("lambda", 10.0, NumberRange::between(kMinLambda, kMaxLambda));
  t->reject_unknown_keys();
  return lambda;
}

Vector3 unit_vector(TomlTable& t, std::string_view key, const Vector3& fallback) {
  const Vector3 v = t.vector3(key, fallback);
  if (!(v.norm() > 1e-9)) t.fail_value(key, "a non-zero direction");
  return v.normalized();
}

InitialCondition read_initial(TomlTable& top, const Model& model, const SetpointEvent& first,
                              const CablesTable& cables) {
  // By default the run starts at the first setpoint's equilibrium (companion
  // eq. 23): its pose, its cables' directions and its thrust directions.
  InitialCondition c;
  c.bar_position = first.setpoint.p_W;
  c.bar_yaw = first.setpoint.yaw;
  c.bar_pitch = first.setpoint.pitch;
  for (int i = 0; i < kVehicles; ++i) {
    c.cable_direction[i] = equilibrium_cable(model, i, first.setpoint).n_W;
    c.thrust_direction[i] = equilibrium_input(model, i, first.setpoint).normalized();
  }
  std::optional<TomlTable> t = top.table("initial");
  if (!t) return c;
  c.bar_position = t->vector3("bar_position", c.bar_position);
  c.bar_yaw = t->number("bar_yaw_deg", c.bar_yaw / kRadiansPerDegree, NumberRange::any()) * kRadiansPerDegree;
  c.bar_pitch =
      t->number("bar_pitch_deg", c.bar_pitch / kRadiansPerDegree, {-90.0, 90.0, false, false}) * kRadiansPerDegree;
  c.bar_velocity = t->vector3("bar_velocity", c.bar_velocity);
  c.bar_angular_velocity = t->vector3("bar_angular_velocity", c.bar_angular_velocity);
  c.integrators_at_equilibrium = t->text("integrators", "zero", {"zero", "equilibrium"}) == "equilibrium";
  c.cable_extent = read_cable_extent(*t, cables);
  for_each_vehicle_entry(*t, "vehicle", false, [&](int i, TomlTable& entry) {
    c.cable_direction[i] = unit_vector(entry, "cable_direction", c.cable_direction[i]);
    if (!(c.cable_direction[i](2) > 0.0)) {
      entry.fail_value("cable_direction", "a direction pointing up (z > 0): the vehicle hangs above the bar");
    }
    c.vehicle_velocity[i] = entry.optional_vector3("velocity");
    c.thrust_direction[i] = unit_vector(entry, "thrust_direction", c.thrust_direction[i]);
    if (c.integrators_at_equilibrium && entry.has("integral")) {
      entry.fail("integral", "conflicts with [initial] integrators = \"equilibrium\"");
    }
    c.integral[i] = entry.number("integral", 0.0, NumberRange::any());
    entry.reject_unknown_keys();
  });
  t->reject_unknown_keys();
  return c;
}

}  // namespace

toml::table parse_scenario_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                    e.source().begin.column, e.description()));
  }
}

ScenarioSpec read_scenario_table(const toml::table& root, const std::string& source) {
  auto file = std::make_shared<const std::string>(source);
  TomlTable top(root, "", file);
  std::string name, description;
  std::int64_t seed = 0;
  if (std::optional<TomlTable> meta = top.table("scenario")) {
    name = meta->text("name", "", {});
    description = meta->text("description", "", {});
    seed = meta->integer("seed", 0, 0, static_cast<std::int64_t>(kMaxSeed));
    meta->reject_unknown_keys();
  }
  Airframes airframes;
  Model model = read_world(top, airframes);
  ControlReading control = read_control(top, model);
  SimulationSettings simulation = read_simulation(top);
  simulation.actuators = airframes.actuators;
  simulation.drag = airframes.drag;
  const CablesTable cables = read_cables(top);
  simulation.cables = cables.settings;
  simulation.wind = read_wind(top, simulation.control_period);
  simulation.seed = static_cast<std::uint64_t>(seed);
  simulation.sensing = read_sensing(top, simulation.control_period);
  const double lambda = read_analysis(top);
  const VerdictSettings verdict = read_verdict(top, simulation.control_period);
  std::vector<SetpointEvent> setpoints;
  std::vector<DisturbanceEvent> disturbances;
  if (std::optional<TomlTable> timeline = top.table("timeline")) {
    setpoints = read_setpoints(*timeline, model, simulation.duration);
    disturbances = read_disturbances(*timeline, simulation.duration);
    timeline->reject_unknown_keys();
  } else {
    setpoints.push_back(SetpointEvent{1, 0.0, PoseSetpoint{}, ""});
  }
  check_thrust_bounds(model, airframes, setpoints);
  InitialCondition initial = read_initial(top, model, setpoints.front(), cables);
  top.reject_unknown_keys();
  if (name.empty()) name = std::filesystem::path(source).stem().string();
  return ScenarioSpec{source, name,    description, model,        control.believed,      control.design, simulation,
                      lambda, initial, setpoints,   disturbances, scenario_digest(root), verdict};
}

ScenarioSpec read_scenario_text(std::string_view text, const std::string& source) {
  return read_scenario_table(parse_scenario_toml(text, source), source);
}

ScenarioSpec read_scenario(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw ScenarioError(fmt::format("{}: cannot open the scenario file: {}", path.string(),
                                    std::filesystem::exists(path, error) ? "not a regular file" : "no such file"));
  }
  std::ifstream in(path);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return read_scenario_text(text.str(), path.string());
}

}  // namespace barsim
