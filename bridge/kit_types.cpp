#include "bridge/kit_types.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <limits>
#include <vector>

#include "core/control/gains.hpp"
#include "core/control/saturation.hpp"
#include "core/model/equilibrium.hpp"
#include "runtime/process/main_support.hpp"

namespace barsim::bridge {

// The public header cannot include core: its count must stay barsim's.
static_assert(kVehicles == barsim::kVehicles);

Vector vector_of(const Vector3& v) { return {v(0), v(1), v(2)}; }

Vector3 vector3_of(const Vector& v) { return {v[0], v[1], v[2]}; }

State state_of(const dds::PlantSample& sample) { return state_of(sample, sample.x); }

State state_of(const dds::PlantSample& sample, const MechanicalState& x) {
  State s;
  s.step = sample.step;
  s.t = sample.t;
  s.p = vector_of(x.p());
  s.n = vector_of(x.n());
  s.v = vector_of(x.v());
  s.w = vector_of(x.w());
  for (int i = 0; i < kVehicles; ++i) {
    s.p_vehicle[static_cast<size_t>(i)] = vector_of(x.p_vehicle(i));
    s.v_vehicle[static_cast<size_t>(i)] = vector_of(x.v_vehicle(i));
  }
  s.tension = sample.tension;
  return s;
}

Setpoint setpoint_of(const SetpointEvent& event) {
  return Setpoint{event.sequence,       vector_of(event.setpoint.p_W), event.setpoint.yaw,
                  event.setpoint.pitch, event.setpoint.normal_force,   event.label};
}

Vehicle vehicle_of(const Scenario& scenario, int index, const std::string& scenario_path) {
  const Model& model = scenario.believed;  // what the vehicle's own controller knows ([control.believed])
  Vehicle v;
  v.id = index + 1;
  v.scenario = scenario_path;
  v.mass = model.m_vehicle(index);
  v.cable_length = model.l(index);
  v.attachment = model.d(index);
  v.bar_mass = model.m();
  v.gravity = model.g();
  v.control_period = scenario.simulation.control_period;
  v.hover_thrust = vector_of(equilibrium_input(model, index));  // companion eq. 24
  return v;
}

VehicleCommand command_of(const Command& c) {
  VehicleCommand out;
  out.thrust = vector3_of(c.thrust);
  out.u = c.u ? vector3_of(*c.u) : out.thrust;
  const double magnitude = out.thrust.norm();
  out.r = c.r ? vector3_of(*c.r) : (magnitude > 0.0 ? Vector3(out.thrust / magnitude) : kE3);
  out.xi = c.xi;
  out.saturated = c.saturated;
  out.r_next = c.next ? vector3_of(c.next->r) : out.r;
  out.xi_next = c.next ? c.next->xi : c.xi;
  return out;
}

ControllerParameters described_parameters(const std::map<std::string, double>& parameters) {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  ControllerParameters p;
  p.bar_mass_estimate = p.vehicle_mass_estimate = kNone;
  std::map<std::string, double*> slots{{"bar_mass_estimate", &p.bar_mass_estimate},
                                       {"mass_estimate", &p.vehicle_mass_estimate}};
  for (const auto& g : kVehicleGainKeys) {
    p.gains.*g.member = kNone;
    slots.emplace(g.key, &(p.gains.*g.member));
  }
  for (const SaturationChannel& ch : kSaturationChannels) {
    slots.emplace(fmt::format("saturation.{}", ch.key), &(p.saturation.*ch.member));  // +inf unless given
  }
  for (const auto& [key, value] : parameters) {
    const auto slot = slots.find(key);
    if (slot == slots.end()) {
      std::vector<std::string> known;
      for (const auto& [k, unused] : slots) known.push_back(k);
      throw dds::UsageError(
          fmt::format("the law's parameters: unknown key \"{}\" (expected one of {})", key, fmt::join(known, ", ")));
    }
    *slot->second = value;
  }
  return p;
}

}  // namespace barsim::bridge
