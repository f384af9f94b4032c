// Compiles a scenario's spec: it implements no equation itself (the
// controllers are companion eqs. 85, 92a, 98 in core/control; the initial
// integrators at equilibrium are companion eq. 51, the initial state is
// projected onto the constraints of paper eq. 3 in core/sim).
#include "core/scenario/scenario.hpp"

#include "core/control/integral_equilibrium.hpp"
#include "core/scenario/scenario_reader.hpp"
#include "core/sim/projection.hpp"

namespace barsim {

Scenario compile_scenario(const ScenarioSpec& s) {
  const ControlSettings control{s.control.mode, s.control.base, controllers_of(s.believed, s.control)};
  return Scenario{s.source,          s.name,    s.description, s.model,        s.believed, control,  s.simulation,
                  s.analysis_lambda, s.initial, s.setpoints,   s.disturbances, s.digest,   s.verdict};
}

Scenario load_scenario(const std::filesystem::path& path) { return compile_scenario(read_scenario(path)); }

Scenario load_scenario(const std::filesystem::path& path, std::optional<double> duration,
                       std::optional<std::uint64_t> seed) {
  ScenarioSpec spec = read_scenario(path);
  if (duration) override_duration(spec, *duration);
  if (seed) override_seed(spec, *seed);
  return compile_scenario(spec);
}

Scenario parse_scenario(std::string_view text, const std::string& source) {
  return compile_scenario(read_scenario_text(text, source));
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
    // p_i = p + d_i n + extent_i l_i n_i: inside its sphere when extent_i < 1
    x.p_vehicle(i) = x.p() + model.d(i) * x.n() + c.cable_extent[i] * model.l(i) * c.cable_direction[i];
    out.taut[i] = !(c.cable_extent[i] < 1.0);
    x.v_vehicle(i) = c.vehicle_velocity[i].value_or(x.v() + model.d(i) * cross<double>(x.w(), x.n()));
    out.r[i] = c.thrust_direction[i];
    out.xi[i] = c.integral[i];
  }
  if (c.integrators_at_equilibrium) out.xi = equilibrium_integrators(model, s.control.vehicles);
  project_positions(model, x, ProjectionSettings{}, out.taut);
  project_velocities(model, x, out.taut);
  return out;
}

}  // namespace barsim
