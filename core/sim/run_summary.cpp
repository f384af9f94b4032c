#include "core/sim/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "core/control/vehicle_controller.hpp"

namespace barsim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

template <typename T> nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

double yaw_of(const Vector3& n) { return std::atan2(n(1), n(0)); }
double pitch_of(const Vector3& n) { return std::asin(std::clamp(n(2) / n.norm(), -1.0, 1.0)); }
double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

RunSummaryBuilder::RunSummaryBuilder(const Scenario& scenario) : scenario_(&scenario) {
  samples_.reserve(static_cast<std::size_t>(scenario.simulation.steps()) + 1);  // a row per step: never regrown
}

void RunSummaryBuilder::add_event(const SetpointEvent& e) {
  setpoints_.insert(std::upper_bound(setpoints_.begin(), setpoints_.end(), e,
                                     [](const auto& a, const auto& b) { return a.time < b.time; }),
                    e);
}

void RunSummaryBuilder::add_event(const DisturbanceEvent& e) { disturbances_.push_back(e); }

void RunSummaryBuilder::add(const StepRecord& r) {
  samples_.push_back(Sample{r.t, r.x.p(), r.x.n(), r.tension,
                            {r.command[0].u.norm(), r.command[1].u.norm()},
                            {r.command[0].saturated != 0, r.command[1].saturated != 0}});
  max_residual_ = std::max(max_residual_, r.residual);
  last_ = r;
}

const PoseSetpoint& RunSummaryBuilder::setpoint_at(double t) const {
  static const PoseSetpoint origin{};
  const double h = scenario_->simulation.control_period;
  const PoseSetpoint* current = &origin;
  for (const SetpointEvent& e : setpoints_) {
    if (static_cast<double>(first_step_at(e.time, h)) * h <= t + 1e-12) current = &e.setpoint;
  }
  return *current;
}

PhaseSummary RunSummaryBuilder::summarise(const std::string& kind, const std::string& label, double start,
                                          double end, const PoseSetpoint* previous) const {
  PhaseSummary s;
  s.kind = kind;
  s.label = label;
  s.start = start;
  s.end = end;
  s.target = setpoint_at(start);
  s.min_tension.fill(std::numeric_limits<double>::infinity());
  const double h = scenario_->simulation.control_period;
  const Vector3 move = previous ? Vector3(s.target.p_W - previous->p_W) : Vector3::Zero();
  const double yaw_step = previous ? angle_difference(s.target.yaw, previous->yaw) : 0.0;
  double steady_position = 0.0, steady_angle = 0.0;
  int steady_count = 0;
  std::optional<double> entered;  // since when the bar has stayed within tolerance
  for (const Sample& x : samples_) {
    if (x.t < start - 1e-12 || x.t >= end - 1e-12) continue;
    const double e_pos = (x.p - s.target.p_W).norm();
    const double e_yaw = angle_difference(yaw_of(x.n), s.target.yaw) * kRadToDeg;
    const double e_pitch = angle_difference(pitch_of(x.n), s.target.pitch) * kRadToDeg;
    const double e_angle = std::max(std::abs(e_yaw), std::abs(e_pitch));
    s.max_position_error = std::max(s.max_position_error, e_pos);
    s.max_angle_error_deg = std::max(s.max_angle_error_deg, e_angle);
    if (move.norm() > 1e-9) {
      s.overshoot = std::max(s.overshoot.value_or(0.0), (x.p - s.target.p_W).dot(move.normalized()));
    }
    if (std::abs(yaw_step) > 1e-9) {
      s.overshoot_deg = std::max(s.overshoot_deg.value_or(0.0), std::copysign(1.0, yaw_step) * e_yaw);
    }
    const bool within = e_pos < kPositionTolerance && e_angle < kAngleToleranceDeg;
    if (!within) {
      entered.reset();
    } else if (!entered) {
      entered = x.t;
    }
    if (x.t >= end - kSteadyStateWindow - 1e-12) {
      steady_position += e_pos;
      steady_angle += e_angle;
      ++steady_count;
    }
    for (size_t j = 0; j < 2; ++j) {
      s.min_tension[j] = std::min(s.min_tension[j], x.tension[j]);
      s.peak_input[j] = std::max(s.peak_input[j], x.input[j]);
      if (x.saturated[j]) s.saturation_time[j] += h;
    }
  }
  if (s.overshoot) s.overshoot_percent = 100.0 * *s.overshoot / move.norm();
  s.settled = entered.has_value();
  if (entered) s.settling_time = *entered - start;
  if (steady_count > 0) {
    s.steady_state_position_error = steady_position / steady_count;
    s.steady_state_angle_error_deg = steady_angle / steady_count;
  }
  return s;
}

RunSummary RunSummaryBuilder::finish() const {
  RunSummary s;
  s.scenario = scenario_->name;
  s.max_residual = max_residual_;
  s.incidents = incidents_;
  if (samples_.empty()) return s;
  const PoseSetpoint& target = setpoint_at(last_.t);
  s.steps = last_.step;
  s.t_final = last_.t;
  s.final_position_error = (last_.x.p() - target.p_W).norm();
  s.final_yaw_error_deg = angle_difference(yaw_of(last_.x.n()), target.yaw) * kRadToDeg;
  s.final_pitch_error_deg = angle_difference(pitch_of(last_.x.n()), target.pitch) * kRadToDeg;
  s.final_speed = last_.x.v().norm();
  s.converged = s.final_position_error < kPositionTolerance && std::abs(s.final_yaw_error_deg) < kAngleToleranceDeg &&
                std::abs(s.final_pitch_error_deg) < kAngleToleranceDeg;

  // Phases: cut at every setpoint (after the first) and every pulse start.
  struct Cut {
    double time;
    std::string kind, label;
    const PoseSetpoint* previous;
  };
  std::vector<Cut> cuts{{0.0, "start", setpoints_.empty() ? "" : setpoints_.front().label, nullptr}};
  for (size_t k = 1; k < setpoints_.size(); ++k) {
    cuts.push_back({setpoints_[k].time, "setpoint", setpoints_[k].label, &setpoints_[k - 1].setpoint});
  }
  for (const DisturbanceEvent& d : disturbances_) cuts.push_back({d.time, "disturbance", d.label, nullptr});
  std::stable_sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.time < b.time; });
  const double end = last_.t + scenario_->simulation.control_period;
  s.all_phases_settled = true;
  for (size_t k = 0; k < cuts.size(); ++k) {
    if (cuts[k].time > last_.t) break;
    const double phase_end = k + 1 < cuts.size() ? std::min(cuts[k + 1].time, end) : end;
    s.phases.push_back(summarise(cuts[k].kind, cuts[k].label, cuts[k].time, phase_end, cuts[k].previous));
    s.all_phases_settled = s.all_phases_settled && s.phases.back().settled;
  }

  const std::array<double, 2> xi_star = equilibrium_integrators(scenario_->model, scenario_->control.vehicles);
  for (size_t j = 0; j < 2; ++j) {
    VehicleRunSummary& v = s.vehicle[j];
    v.min_tension = std::numeric_limits<double>::infinity();
    for (const Sample& x : samples_) {
      v.min_tension = std::min(v.min_tension, x.tension[j]);
      v.peak_input = std::max(v.peak_input, x.input[j]);
      if (x.saturated[j]) ++v.saturated_steps;
    }
    v.xi_final = last_.command[j].xi;
    v.xi_equilibrium = xi_star[j];
  }
  return s;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json vehicles = nlohmann::json::object();
  for (size_t j = 0; j < 2; ++j) {
    const VehicleRunSummary& v = s.vehicle[j];
    vehicles[std::to_string(j + 1)] = {{"xi_final", v.xi_final},
                                       {"xi_equilibrium", v.xi_equilibrium},
                                       {"xi_error", v.xi_final - v.xi_equilibrium},
                                       {"min_tension_N", v.min_tension},
                                       {"peak_input_N", v.peak_input},
                                       {"saturated_steps", v.saturated_steps}};
  }
  nlohmann::json phases = nlohmann::json::array();
  for (const PhaseSummary& p : s.phases) {
    phases.push_back({{"kind", p.kind},
                      {"label", p.label},
                      {"start_s", p.start},
                      {"end_s", p.end},
                      {"target", {{"position", {p.target.p_W(0), p.target.p_W(1), p.target.p_W(2)}},
                                  {"yaw_deg", p.target.yaw * kRadToDeg},
                                  {"pitch_deg", p.target.pitch * kRadToDeg}}},
                      {"settled", p.settled},
                      {"settling_time_s", optional_json(p.settling_time)},
                      {"max_position_error_m", p.max_position_error},
                      {"max_angle_error_deg", p.max_angle_error_deg},
                      {"overshoot_m", optional_json(p.overshoot)},
                      {"overshoot_percent", optional_json(p.overshoot_percent)},
                      {"overshoot_deg", optional_json(p.overshoot_deg)},
                      {"steady_state_position_error_m", p.steady_state_position_error},
                      {"steady_state_angle_error_deg", p.steady_state_angle_error_deg},
                      {"min_tension_N", p.min_tension},
                      {"peak_input_N", p.peak_input},
                      {"saturation_time_s", p.saturation_time}});
  }
  nlohmann::json incidents = nlohmann::json::array();
  for (const RunIncident& i : s.incidents) {
    incidents.push_back({{"step", i.step}, {"t", i.t}, {"kind", i.kind}, {"vehicle", i.vehicle},
                         {"latency_s", i.latency}, {"message", i.message}});
  }
  return {{"scenario", s.scenario},
          {"status", s.status},
          {"incidents", incidents},
          {"steps", s.steps},
          {"t_final", s.t_final},
          {"final",
           {{"position_error_m", s.final_position_error},
            {"yaw_error_deg", s.final_yaw_error_deg},
            {"pitch_error_deg", s.final_pitch_error_deg},
            {"speed_m_s", s.final_speed}}},
          {"converged", s.converged},
          {"all_phases_settled", s.all_phases_settled},
          {"tolerances", {{"position_m", kPositionTolerance}, {"angle_deg", kAngleToleranceDeg},
                          {"steady_state_window_s", kSteadyStateWindow}}},
          {"max_constraint_residual", s.max_residual},
          {"vehicles", vehicles},
          {"phases", phases}};
}

std::string phases_table(const nlohmann::json& summary) {
  const auto number = [](const nlohmann::json& v, const char* format) {
    return v.is_null() ? std::string("-") : fmt::format(fmt::runtime(format), v.get<double>());
  };
  std::string out = fmt::format("  {:<3} {:<11} {:<26} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8}\n", "", "phase",
                                "label", "start", "settling", "overshoot", "overshoot", "ss error", "min T", "peak u");
  out += fmt::format("  {:<3} {:<11} {:<26} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8}\n", "", "", "", "[s]", "[s]",
                     "[m]", "[deg]", "[m]", "[N]", "[N]");
  int k = 0;
  for (const nlohmann::json& p : summary.at("phases")) {
    const std::string settling = p.at("settled").get<bool>() ? number(p.at("settling_time_s"), "{:.2f}") : "never";
    const auto& tension = p.at("min_tension_N");
    const auto& input = p.at("peak_input_N");
    out += fmt::format("  {:<3} {:<11} {:<26} {:>7.2f} {:>9} {:>9} {:>9} {:>9.4f} {:>8.2f} {:>8.2f}\n", ++k,
                       p.at("kind").get<std::string>(), p.at("label").get<std::string>().substr(0, 26),
                       p.at("start_s").get<double>(), settling, number(p.at("overshoot_m"), "{:.3f}"),
                       number(p.at("overshoot_deg"), "{:.2f}"), p.at("steady_state_position_error_m").get<double>(),
                       std::min(tension[0].get<double>(), tension[1].get<double>()),
                       std::max(input[0].get<double>(), input[1].get<double>()));
  }
  return out;
}

}  // namespace barsim
