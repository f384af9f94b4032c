#include "uav_agent/reference_law.hpp"

#include <fmt/format.h>

#include "core/control/gains.hpp"
#include "core/control/saturation.hpp"

namespace barsim::agent {
namespace {

Vector3 vector3_of(const bridge::Vector& v) { return {v[0], v[1], v[2]}; }
bridge::Vector vector_of(const Vector3& v) { return {v(0), v(1), v(2)}; }

MechanicalState mechanical_state_of(const bridge::State& s) {
  MechanicalState x;
  x.p() = vector3_of(s.p);
  x.n() = vector3_of(s.n);
  x.v() = vector3_of(s.v);
  x.w() = vector3_of(s.w);
  for (int i = 0; i < kVehicles; ++i) {
    x.p_vehicle(i) = vector3_of(s.p_vehicle[static_cast<size_t>(i)]);
    x.v_vehicle(i) = vector3_of(s.v_vehicle[static_cast<size_t>(i)]);
  }
  return x;
}

}  // namespace

ReferenceLaw::ReferenceLaw(const bridge::Vehicle& vehicle)
    : scenario_(load_scenario(vehicle.scenario)),
      index_(Model::index_of_id(vehicle.id)),
      controller_(scenario_.believed, index_, scenario_.control.vehicles[static_cast<size_t>(index_)]) {
  const InitialState start = initial_state(scenario_);
  controller_.reset(start.r[static_cast<size_t>(index_)], start.xi[static_cast<size_t>(index_)]);
}

bridge::Command ReferenceLaw::update(const bridge::State& state, const bridge::Setpoint& setpoint,
                                     const bridge::Vehicle& vehicle) {
  if (state.resume_from) controller_.reset(vector3_of(state.resume_from->r), state.resume_from->xi);
  if (setpoint.sequence != applied_setpoint_) {
    controller_.set_setpoint(
        PoseSetpoint{vector3_of(setpoint.position), setpoint.yaw, setpoint.pitch, setpoint.normal_force});
    applied_setpoint_ = setpoint.sequence;
  }
  const VehicleCommand c = controller_.update(mechanical_state_of(state), vehicle.control_period);
  return bridge::Command{vector_of(c.thrust), vector_of(c.u),
                         vector_of(c.r),      c.xi,
                         c.saturated,         bridge::Onboard{vector_of(c.r_next), c.xi_next}};
}

std::map<std::string, double> ReferenceLaw::parameters() const {
  const ControllerParameters& p = controller_.parameters();
  std::map<std::string, double> out{{"bar_mass_estimate", p.bar_mass_estimate},
                                    {"mass_estimate", p.vehicle_mass_estimate}};
  for (const auto& g : kVehicleGainKeys) out.emplace(g.key, p.gains.*g.member);
  for (const SaturationChannel& ch : kSaturationChannels) {
    out.emplace(fmt::format("saturation.{}", ch.key), p.saturation.*ch.member);
  }
  return out;
}

}  // namespace barsim::agent
