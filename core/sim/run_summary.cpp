#include "core/sim/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace barsim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The setpoint in force at step k.
const PoseSetpoint& setpoint_at(const Scenario& s, std::int64_t k) {
  const PoseSetpoint* current = &s.setpoints.front().setpoint;
  for (const SetpointEvent& e : s.setpoints) {
    if (first_step_at(e.time, s.simulation.control_period) <= k) current = &e.setpoint;
  }
  return *current;
}

}  // namespace

double yaw_of(const Vector3& n) { return std::atan2(n(1), n(0)); }
double pitch_of(const Vector3& n) { return std::asin(std::clamp(n(2) / n.norm(), -1.0, 1.0)); }
double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

RunSummaryBuilder::RunSummaryBuilder(const Scenario& scenario) : scenario_(&scenario) {
  summary_.scenario = scenario.name;
  for (VehicleRunSummary& v : summary_.vehicle) v.min_tension = std::numeric_limits<double>::infinity();
}

void RunSummaryBuilder::add(const StepRecord& r) {
  for (int j = 0; j < 2; ++j) {
    VehicleRunSummary& v = summary_.vehicle[j];
    v.min_tension = std::min(v.min_tension, r.tension[j]);
    v.peak_input = std::max(v.peak_input, r.command[j].u.norm());
    if (r.command[j].saturated != 0) ++v.saturated_steps;
  }
  summary_.max_residual = std::max(summary_.max_residual, r.residual);
  last_ = r;
  any_ = true;
}

RunSummary RunSummaryBuilder::finish() const {
  RunSummary s = summary_;
  if (!any_) return s;
  const PoseSetpoint& target = setpoint_at(*scenario_, last_.step);
  s.steps = last_.step;
  s.t_final = last_.t;
  s.final_position_error = (last_.x.p() - target.p_W).norm();
  s.final_yaw_error_deg = angle_difference(yaw_of(last_.x.n()), target.yaw) * kRadToDeg;
  s.final_pitch_error_deg = angle_difference(pitch_of(last_.x.n()), target.pitch) * kRadToDeg;
  s.final_speed = last_.x.v().norm();
  s.converged = s.final_position_error < kPositionTolerance && std::abs(s.final_yaw_error_deg) < kAngleToleranceDeg &&
                std::abs(s.final_pitch_error_deg) < kAngleToleranceDeg;
  const std::array<double, 2> xi_star = equilibrium_integrators(scenario_->model, scenario_->control.vehicles);
  for (int j = 0; j < 2; ++j) {
    s.vehicle[j].xi_final = last_.command[j].xi;
    s.vehicle[j].xi_equilibrium = xi_star[j];
  }
  return s;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json vehicles = nlohmann::json::object();
  for (int j = 0; j < 2; ++j) {
    const VehicleRunSummary& v = s.vehicle[j];
    vehicles[std::to_string(j + 1)] = {{"xi_final", v.xi_final},
                                       {"xi_equilibrium", v.xi_equilibrium},
                                       {"xi_error", v.xi_final - v.xi_equilibrium},
                                       {"min_tension_N", v.min_tension},
                                       {"peak_input_N", v.peak_input},
                                       {"saturated_steps", v.saturated_steps}};
  }
  return {{"scenario", s.scenario},
          {"status", s.status},
          {"steps", s.steps},
          {"t_final", s.t_final},
          {"final",
           {{"position_error_m", s.final_position_error},
            {"yaw_error_deg", s.final_yaw_error_deg},
            {"pitch_error_deg", s.final_pitch_error_deg},
            {"speed_m_s", s.final_speed}}},
          {"converged", s.converged},
          {"tolerances", {{"position_m", kPositionTolerance}, {"angle_deg", kAngleToleranceDeg}}},
          {"max_constraint_residual", s.max_residual},
          {"vehicles", vehicles}};
}

}  // namespace barsim
