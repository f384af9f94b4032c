#include "core/scenario/scenario.hpp"

#include "core/scenario/scenario_table.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/control/integral_equilibrium.hpp"
#include "core/model/units.hpp"
#include "core/scenario/bar_reader.hpp"
#include "core/scenario/scenario_digest.hpp"
#include "core/scenario/setpoint_pose.hpp"
#include "core/sim/event_limits.hpp"
#include "core/sim/projection.hpp"

namespace barsim {
namespace {

/// [simulation] control_period at least this [s] (with [verdict] window,
/// it bounds the summary's memory: verdict_settings.hpp).
constexpr double kMinControlPeriod = 1e-5;
constexpr double kMaxSteps = 2e9;

VehicleParameters read_vehicle(TomlTable& t, const BarShape& bar) {
  VehicleParameters v;
  v.id = static_cast<int>(t.integer("id", std::nullopt, 1, 2));
  v.mass = t.number("mass", std::nullopt, NumberRange::positive());
  v.cable_length = t.number("cable_length", std::nullopt, NumberRange::positive());
  v.attachment = read_attachment(t, bar, v.id - 1);
  t.reject_unknown_keys();
  return v;
}

/// Reads [[name]] entries keyed by id 1 and 2, in id order; every id at most once.
template <typename Read>
void for_each_vehicle_entry(TomlTable& parent, std::string_view name, bool require_both, Read&& read) {
  std::vector<TomlTable> entries = parent.array_of_tables(name);
  std::array<std::optional<int>, kVehicles> line_of_id;  ///< set once the id is read
  for (TomlTable& entry : entries) {
    const int id = static_cast<int>(entry.integer("id", std::nullopt, 1, 2));
    if (line_of_id[id - 1]) {
      entry.fail("id", fmt::format("duplicate vehicle id {}: already given at line {}; expected ids 1 and 2 once each",
                                   id, *line_of_id[id - 1]));
    }
    line_of_id[id - 1] = entry.line_of("id");
    read(id - 1, entry);
  }
  if (require_both && (!line_of_id[0] || !line_of_id[1])) {
    parent.fail(name, fmt::format("expected two [[{}]] entries, with id = 1 and id = 2", parent.key_path(name)));
  }
}

Model read_world(TomlTable& top) {
  std::optional<TomlTable> world = top.table("world");
  if (!world) top.fail("world", "missing required table [world] (bar and vehicles)");
  ModelParameters p;
  p.g = world->number("g", 9.81, NumberRange::positive());
  std::optional<TomlTable> bar = world->table("bar");
  if (!bar) world->fail("bar", "missing required table [world.bar] (mass, inertia)");
  const BarShape shape = read_bar(*bar);
  p.bar = shape.parameters;
  std::array<int, kVehicles> attachment_line{0, 0};
  for_each_vehicle_entry(*world, "vehicle", true, [&](int i, TomlTable& entry) {
    p.vehicle[i] = read_vehicle(entry, shape);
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

/// Reads every gain of a key table (base or per-vehicle gains), each required.
template <typename Gains, size_t N>
Gains read_gains(TomlTable& t, const std::array<GainKey<Gains>, N>& keys) {
  Gains g;
  for (const GainKey<Gains>& k : keys) {
    g.*k.member = t.number(k.key, std::nullopt, k.positive ? NumberRange::positive() : NumberRange::any());
  }
  return g;
}

/// Refuses, with why, any key of the table that is in t.
template <typename Gains, size_t N>
void refuse_gain_keys(TomlTable& t, const std::array<GainKey<Gains>, N>& keys, std::string_view why) {
  for (const GainKey<Gains>& k : keys) {
    if (t.has(k.key)) t.fail(k.key, why);
  }
}

SaturationLimits read_saturation(TomlTable& control) {
  SaturationLimits s;
  std::optional<TomlTable> t = control.table("saturation");
  if (!t) return s;
  for (const SaturationChannel& c : kSaturationChannels) {
    s.*c.member = t->number(c.key, kNoSaturation, NumberRange::positive());
  }
  t->reject_unknown_keys();
  return s;
}

/// Companion eqs. 49-50: with every channel saturated, each vehicle's input
/// must stay bounded away from zero (|u_j - u_hat_j| <= u_bar_j < |u_hat_j|),
/// or the desired attitude u_j/|u_j| can become undefined.
void check_input_bound(TomlTable& control, const Model& model, const std::array<ControllerParameters, kVehicles>& c) {
  if (!c[0].saturation.all_finite()) return;  // some channel unbounded: eq. 50 gives no bound to check
  for (size_t j = 0; j < kVehicles; ++j) {
    const double bound =
        input_bound(model.m_vehicle(static_cast<int>(j)), model.d(static_cast<int>(j)), c[j].gains, c[j].saturation);
    const double feedforward =
        hover_input(model, static_cast<int>(j), c[j].bar_mass_estimate, c[j].vehicle_mass_estimate).norm();
    if (!(bound < feedforward)) {
      control.fail("saturation",
                   fmt::format("the limits let vehicle {}'s input deviate by up to {:.4g} N from its feedforward "
                               "{:.4g} N, so its thrust could vanish: expected the bound of companion eqs. 49-50 "
                               "below {:.4g} N (smaller limits or gains)",
                               j + 1, bound, feedforward, feedforward));
    }
  }
}

/// The gains of a key table, k_r refused and ideal when the vehicles the
/// table is for are all fully actuated.
template <typename Gains, size_t N>
Gains read_gains_for(TomlTable& t, const std::array<GainKey<Gains>, N>& keys, bool ideal_attitude) {
  if (!ideal_attitude) return read_gains(t, keys);
  if (t.has("k_r")) t.fail("k_r", "is not used by a fully actuated vehicle (actuation = \"full\"): leave it out");
  Gains g;
  for (const GainKey<Gains>& k : keys) {
    g.*k.member = k.key == "k_r" ? kIdealAttitudeGain : t.number(k.key, std::nullopt, NumberRange::any());
  }
  return g;
}

ControlSettings read_control(TomlTable& top, const Model& model) {
  std::optional<TomlTable> control = top.table("control");
  if (!control) top.fail("control", "missing required table [control] (gains)");
  ControlSettings c;
  const std::string mode = control->text("gains", "designed", {"designed", "explicit"});
  c.mode = mode == "explicit" ? GainMode::kExplicit : GainMode::kDesigned;
  if (c.mode == GainMode::kExplicit) {
    refuse_gain_keys(*control, kBaseGainKeys,
                     "base gains are not used with gains = \"explicit\"; give each vehicle's gains in "
                     "[[control.vehicle]] instead");
  }
  const double bar_mass_estimate = control->number("bar_mass_estimate", 0.0, NumberRange::non_negative());
  const SaturationLimits saturation = read_saturation(*control);
  std::array<double, kVehicles> mass_estimate{model.m_vehicle(0), model.m_vehicle(1)};
  std::array<bool, kVehicles> full{false, false};  ///< actuation = "full"
  VehicleGainsPair gains{};
  for_each_vehicle_entry(*control, "vehicle", c.mode == GainMode::kExplicit, [&](int i, TomlTable& entry) {
    mass_estimate[i] = entry.number("mass_estimate", model.m_vehicle(i), NumberRange::positive());
    full[static_cast<size_t>(i)] = entry.text("actuation", "under", {"under", "full"}) == "full";
    if (c.mode == GainMode::kExplicit) {
      gains[i] = read_gains_for(entry, kVehicleGainKeys, full[static_cast<size_t>(i)]);
    } else {
      refuse_gain_keys(entry, kVehicleGainKeys, "per-vehicle gains need [control] gains = \"explicit\"");
    }
    entry.reject_unknown_keys();
  });
  if (c.mode == GainMode::kDesigned) c.base = read_gains_for(*control, kBaseGainKeys, full[0] && full[1]);
  for (int i = 0; i < kVehicles; ++i) {
    const double needed =
        std::abs(hover_input(model, i, bar_mass_estimate, mass_estimate[i])(2) - equilibrium_input(model, i)(2)) /
        model.m_vehicle(i);
    if (!(needed < saturation.integral)) {
      control->fail("saturation", fmt::format("integral = {} m/s^2 cannot carry what vehicle {}'s feedforward "
                                              "misses ({} m/s^2); expected integral > {}",
                                              saturation.integral, i + 1, needed, needed));
    }
  }
  if (c.mode == GainMode::kDesigned) {
    c.vehicles = designed_controllers(model, c.base, saturation, bar_mass_estimate, mass_estimate, full);
  } else {
    for (size_t i = 0; i < kVehicles; ++i) {
      c.vehicles[i] = ControllerParameters{gains[i], saturation, bar_mass_estimate, mass_estimate[i]};
    }
  }
  check_input_bound(*control, model, c.vehicles);
  control->reject_unknown_keys();
  return c;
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

/// Refuses an event outside the limits of core/sim/event_limits.hpp, naming its key.
void check_event(TomlTable& t, const std::optional<EventProblem>& problem) {
  if (problem) t.fail_value(problem->key, fmt::format("{} ({})", problem->expected, problem->what));
}

/// F* [N] from normal_force, or from normal_force_ratio r = F* / (m g / 2)
/// (companion eq. 104); 0 when neither is given.
double read_normal_force(TomlTable& t, const Model& model) {
  if (t.has("normal_force") && t.has("normal_force_ratio")) {
    t.fail("normal_force_ratio", "conflicts with normal_force: give one of the two");
  }
  const double ratio = t.number("normal_force_ratio", 0.0, NumberRange::any());
  const double force = t.number("normal_force", 0.0, NumberRange::any());
  return t.has("normal_force_ratio") ? ratio * model.m() * model.g() / 2.0 : force;
}

/// The [[timeline.<kind>]] tables; more than a run may have are refused.
std::vector<TomlTable> events_of(TomlTable& timeline, std::string_view kind) {
  std::vector<TomlTable> tables = timeline.array_of_tables(kind);
  if (tables.size() > kMaxEventsOfAKind) {
    timeline.fail(kind, fmt::format("{} {}s: expected at most {} (a run's limit on each kind of event)", tables.size(),
                                    kind, kMaxEventsOfAKind));
  }
  return tables;
}

/// The entries in time order: stable, so that entries with equal times keep their file order.
std::vector<size_t> time_order(const std::vector<SetpointEvent>& events) {
  std::vector<size_t> order(events.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return events[a].time < events[b].time; });
  return order;
}

std::vector<SetpointEvent> read_setpoints(TomlTable& timeline, const Model& model, double run_end) {
  std::vector<TomlTable> tables = events_of(timeline, "setpoint");
  std::vector<SetpointEvent> events(tables.size());
  std::vector<PoseEntry> poses;
  for (size_t k = 0; k < tables.size(); ++k) {
    events[k].time = tables[k].number("time", std::nullopt, NumberRange::non_negative());
    poses.push_back(read_pose(tables[k]));
  }
  // A relative pose is relative to the setpoint before it in time.
  const std::vector<size_t> order = time_order(events);
  for (size_t k = 0; k < order.size(); ++k) {
    const PoseSetpoint* before = k == 0 ? nullptr : &events[order[k - 1]].setpoint;
    events[order[k]].setpoint = resolve_pose(tables[order[k]], poses[order[k]], before);
  }
  for (size_t k = 0; k < tables.size(); ++k) {
    TomlTable& t = tables[k];
    SetpointEvent& e = events[k];
    const bool by_ratio = t.has("normal_force_ratio");
    e.setpoint.normal_force = read_normal_force(t, model);
    e.label = t.text("label", "", {});
    if (std::optional<EventProblem> problem = setpoint_problem(e, run_end)) {
      problem->key = given_key(poses[k], problem->key);
      check_event(t, problem);
    }
    if (const auto problem = equilibrium_problem(model, e.setpoint)) {
      t.fail(by_ratio ? "normal_force_ratio" : "normal_force", *problem);
    }
    t.reject_unknown_keys();
  }
  std::vector<SetpointEvent> out;
  for (size_t k : order) out.push_back(events[k]);
  if (out.empty()) out.push_back(SetpointEvent{});
  if (out.front().time != 0.0) {
    timeline.fail("setpoint",
                  fmt::format("the earliest setpoint is at time = {} s: expected one at time = 0", out.front().time));
  }
  for (size_t k = 0; k < out.size(); ++k) out[k].sequence = static_cast<std::uint32_t>(k + 1);
  return out;
}

std::vector<DisturbanceEvent> read_disturbances(TomlTable& timeline, double run_end) {
  std::vector<DisturbanceEvent> out;
  for (TomlTable& t : events_of(timeline, "disturbance")) {
    DisturbanceEvent e;
    e.time = t.number("time", std::nullopt, NumberRange::non_negative());
    e.duration = t.number("duration", std::nullopt, NumberRange::positive());
    const std::string target = t.text("target", std::nullopt, {"bar", "vehicle1", "vehicle2"});
    e.target = target == "bar"        ? DisturbanceTarget::kBar
               : target == "vehicle1" ? DisturbanceTarget::kVehicle1
                                      : DisturbanceTarget::kVehicle2;
    e.force = t.vector3("force", std::nullopt);
    if (e.target == DisturbanceTarget::kBar) {
      e.bar_offset = t.number("bar_offset", 0.0, NumberRange::any());
    } else if (t.has("bar_offset")) {
      t.fail("bar_offset", "only a disturbance with target = \"bar\" has a bar_offset");
    }
    e.label = t.text("label", "", {});
    check_event(t, disturbance_problem(e, run_end));
    t.reject_unknown_keys();
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  for (size_t k = 0; k < out.size(); ++k) out[k].sequence = static_cast<std::uint32_t>(k + 1);
  return out;
}

Vector3 unit_vector(TomlTable& t, std::string_view key, const Vector3& fallback) {
  const Vector3 v = t.vector3(key, fallback);
  if (!(v.norm() > 1e-9)) t.fail_value(key, "a non-zero direction");
  return v.normalized();
}

InitialCondition read_initial(TomlTable& top, const Model& model, const SetpointEvent& first) {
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

std::int64_t SimulationSettings::steps() const { return first_step_at(duration, control_period); }

std::optional<std::string> steps_problem(const SimulationSettings& s) {
  const double steps = s.duration / s.control_period;  // before any cast to an integer
  if (steps <= kMaxSteps) return std::nullopt;
  return fmt::format("{} s at a control period of {} s is {:.0f} steps: expected at most 2e9", s.duration,
                     s.control_period, steps);
}

void override_duration(Scenario& scenario, double duration) {
  if (!(std::isfinite(duration) && duration > 0.0)) {
    throw ScenarioError(fmt::format("--duration {}: expected a finite duration > 0 s", duration));
  }
  SimulationSettings s = scenario.simulation;
  s.duration = duration;
  if (const std::optional<std::string> problem = steps_problem(s)) {
    throw ScenarioError(fmt::format("--duration {}: {}", duration, *problem));
  }
  scenario.simulation = s;
}

PlantSettings SimulationSettings::plant() const {
  PlantSettings p;
  p.step = control_period;
  p.substeps = substeps;
  return p;
}

toml::table parse_scenario_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                    e.source().begin.column, e.description()));
  }
}

Scenario parse_scenario(std::string_view text, const std::string& source) {
  return parse_scenario_table(parse_scenario_toml(text, source), source);
}

Scenario parse_scenario_table(const toml::table& root, const std::string& source) {
  auto file = std::make_shared<const std::string>(source);
  TomlTable top(root, "", file);
  std::string name, description;
  if (std::optional<TomlTable> meta = top.table("scenario")) {
    name = meta->text("name", "", {});
    description = meta->text("description", "", {});
    meta->reject_unknown_keys();
  }
  Model model = read_world(top);
  ControlSettings control = read_control(top, model);
  SimulationSettings simulation = read_simulation(top);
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
  InitialCondition initial = read_initial(top, model, setpoints.front());
  top.reject_unknown_keys();
  if (name.empty()) name = std::filesystem::path(source).stem().string();
  return Scenario{source,    name,         description,           model,  control, simulation, lambda, initial,
                  setpoints, disturbances, scenario_digest(root), verdict};
}

Scenario load_scenario(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw ScenarioError(fmt::format("{}: cannot open the scenario file: {}", path.string(),
                                    std::filesystem::exists(path, error) ? "not a regular file" : "no such file"));
  }
  std::ifstream in(path);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path.string());
}

InitialState initial_state(const Scenario& s) {
  const Model& model = s.model;
  const InitialCondition& c = s.initial;
  InitialState out;
  MechanicalState& x = out.x;
  x.p() = c.bar_position;
  x.n() = bar_direction(c.bar_yaw, c.bar_pitch);
  x.v() = c.bar_velocity;
  x.w() = c.bar_angular_velocity - x.n() * x.n().dot(c.bar_angular_velocity);
  for (int i = 0; i < kVehicles; ++i) {
    x.p_vehicle(i) = x.p() + model.d(i) * x.n() + model.l(i) * c.cable_direction[i];
    x.v_vehicle(i) = c.vehicle_velocity[i].value_or(x.v() + model.d(i) * cross<double>(x.w(), x.n()));
    out.r[i] = c.thrust_direction[i];
    out.xi[i] = c.integral[i];
  }
  if (c.integrators_at_equilibrium) out.xi = equilibrium_integrators(model, s.control.vehicles);
  project_positions(model, x, ProjectionSettings{});
  project_velocities(model, x);
  return out;
}

}  // namespace barsim
