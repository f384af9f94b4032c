#include "core/run/run_summary.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/control/integral_equilibrium.hpp"
#include "core/model/units.hpp"

namespace barsim {

nlohmann::json incident_json(const RunIncident& i) {
  return {{"step", i.step},      {"t", i.t}, {"kind", i.kind}, {"vehicle", i.vehicle}, {"latency_s", i.latency},
          {"message", i.message}};
}
namespace {

template <typename T>
nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

double yaw_of(const Vector3& n) { return std::atan2(n(1), n(0)); }
double pitch_of(const Vector3& n) { return std::asin(std::clamp(n(2) / n.norm(), -1.0, 1.0)); }
double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

RunSummaryBuilder::RunSummaryBuilder(const Scenario& scenario) : scenario_(&scenario) {
  // Phases: cut at every setpoint (after the first) and every pulse start.
  const std::vector<SetpointEvent>& setpoints = scenario.setpoints;
  cuts_.push_back({0.0, "start", setpoints.empty() ? "" : setpoints.front().label, setpoint_at(0.0), std::nullopt});
  for (size_t k = 1; k < setpoints.size(); ++k) {
    cuts_.push_back(
        {setpoints[k].time, "setpoint", setpoints[k].label, setpoint_at(setpoints[k].time), setpoints[k - 1].setpoint});
  }
  for (const DisturbanceEvent& d : scenario.disturbances) {
    cuts_.push_back({d.time, "disturbance", d.label, setpoint_at(d.time), std::nullopt});
  }
  std::stable_sort(cuts_.begin(), cuts_.end(), [](const Cut& a, const Cut& b) { return a.time < b.time; });
  accumulators_.resize(cuts_.size());
  for (VehicleRunSummary& v : vehicles_) v.min_tension = std::numeric_limits<double>::infinity();
}

const PoseSetpoint& RunSummaryBuilder::setpoint_at(double t) const {
  static const PoseSetpoint origin{};
  const double h = scenario_->simulation.control_period;
  const PoseSetpoint* current = &origin;
  for (const SetpointEvent& e : scenario_->setpoints) {
    if (static_cast<double>(first_step_at(e.time, h)) * h <= t + 1e-12) current = &e.setpoint;
  }
  return *current;
}

void RunSummaryBuilder::accumulate(Accumulator& a, const Cut& cut, double t, double e_pos, double e_yaw, double e_angle,
                                   const StepRecord& r) const {
  const PoseSetpoint& target = cut.target;
  a.reached = true;
  a.max_position_error = std::max(a.max_position_error, e_pos);
  a.max_angle_error_deg = std::max(a.max_angle_error_deg, e_angle);
  if (cut.previous) {
    const Vector3 move = target.p_W - cut.previous->p_W;
    if (move.norm() > 1e-9)
      a.overshoot = std::max(a.overshoot.value_or(0.0), (r.x.p() - target.p_W).dot(move.normalized()));
    const double yaw_step = angle_difference(target.yaw, cut.previous->yaw);
    if (std::abs(yaw_step) > 1e-9) {
      a.overshoot_deg = std::max(a.overshoot_deg.value_or(0.0), std::copysign(1.0, yaw_step) * e_yaw);
    }
  }
  const bool within = e_pos < kPositionTolerance && e_angle < kAngleToleranceDeg;
  if (!within) {
    a.entered.reset();
  } else if (!a.entered) {
    a.entered = t;
  }
  for (size_t j = 0; j < kVehicles; ++j) {
    a.min_tension[j] = std::min(a.min_tension[j], r.tension[j]);
    a.peak_input[j] = std::max(a.peak_input[j], r.command[j].u.norm());
    if (r.command[j].saturated != 0) a.saturation_time[j] += scenario_->simulation.control_period;
  }
}

void RunSummaryBuilder::close_window(Accumulator& a, const std::deque<WindowSample>& window, double end) {
  for (const WindowSample& w : window) {
    if (w.t < end - kSteadyStateWindow - 1e-12) continue;
    a.steady_position += w.position_error;
    a.steady_angle += w.angle_error_deg;
    ++a.steady_count;
  }
}

void RunSummaryBuilder::add(const StepRecord& r) {
  // The sample belongs to the latest phase that has started by its time.
  const size_t before = current_;
  while (current_ + 1 < cuts_.size() && cuts_[current_ + 1].time - 1e-12 <= r.t) ++current_;
  if (current_ != before) {  // the phases skipped in between had no samples
    close_window(accumulators_[before], window_, cuts_[before + 1].time);
    window_.clear();
  }
  const Cut& cut = cuts_[current_];
  const double e_pos = (r.x.p() - cut.target.p_W).norm();
  const double e_yaw = angle_difference(yaw_of(r.x.n()), cut.target.yaw) * kDegreesPerRadian;
  const double e_pitch = angle_difference(pitch_of(r.x.n()), cut.target.pitch) * kDegreesPerRadian;
  const double e_angle = std::max(std::abs(e_yaw), std::abs(e_pitch));
  accumulate(accumulators_[current_], cut, r.t, e_pos, e_yaw, e_angle, r);
  // Only the last kSteadyStateWindow seconds can count for the steady state.
  window_.push_back({r.t, e_pos, e_angle});
  while (window_.front().t < r.t - kSteadyStateWindow - 1e-12) window_.pop_front();
  for (size_t j = 0; j < kVehicles; ++j) {
    VehicleRunSummary& v = vehicles_[j];
    v.min_tension = std::min(v.min_tension, r.tension[j]);
    v.peak_input = std::max(v.peak_input, r.command[j].u.norm());
    if (r.command[j].saturated != 0) ++v.saturated_steps;
  }
  max_residual_ = std::max(max_residual_, r.residual);
  last_ = r;
}

std::vector<TimelineEntry> RunSummaryBuilder::timeline(std::int64_t last_step) const {
  const double h = scenario_->simulation.control_period;
  std::vector<TimelineEntry> out;
  const auto entry = [&](const std::string& kind, std::uint32_t sequence, double time, const std::string& label,
                         std::int64_t step, std::initializer_list<const char*> appliers) {
    TimelineEntry e{kind, sequence, time, label, step, {}, step <= last_step};
    for (const AppliedEvent& a : applied_) {
      if (a.kind == kind && a.sequence == sequence) e.applied.push_back(a);
    }
    for (const char* who : appliers) {
      e.applied_by_all = e.applied_by_all && std::any_of(e.applied.begin(), e.applied.end(),
                                                         [&](const AppliedEvent& a) { return a.by == who; });
    }
    out.push_back(std::move(e));
  };
  for (const SetpointEvent& e : scenario_->setpoints) {
    entry("setpoint", e.sequence, e.time, e.label, first_step_at(e.time, h), {"agent 1", "agent 2"});
  }
  for (const DisturbanceEvent& e : scenario_->disturbances) {
    entry("disturbance", e.sequence, e.time, e.label, first_step_acting(e, h), {"plant"});
  }
  return out;
}

PhaseSummary RunSummaryBuilder::summary_of(size_t k, const Accumulator& a) const {
  const Cut& cut = cuts_[k];
  PhaseSummary s;
  s.kind = cut.kind;
  s.label = cut.label;
  s.start = cut.time;
  s.target = cut.target;
  s.max_position_error = a.max_position_error;
  s.max_angle_error_deg = a.max_angle_error_deg;
  s.overshoot = a.overshoot;
  s.overshoot_deg = a.overshoot_deg;
  s.min_tension = a.min_tension;
  s.peak_input = a.peak_input;
  s.saturation_time = a.saturation_time;
  if (s.overshoot) s.overshoot_percent = 100.0 * *s.overshoot / (cut.target.p_W - cut.previous->p_W).norm();
  s.settled = a.entered.has_value();
  if (a.entered) s.settling_time = *a.entered - cut.time;
  if (a.steady_count > 0) {
    s.steady_state_position_error = a.steady_position / a.steady_count;
    s.steady_state_angle_error_deg = a.steady_angle / a.steady_count;
  }
  return s;
}

RunSummary RunSummaryBuilder::finish() const {
  RunSummary s;
  s.scenario = scenario_->name;
  s.max_residual = max_residual_;
  s.incidents = incidents_;
  s.rejected = rejected_;
  if (!last_) return s;
  s.timeline = timeline(last_->step);
  s.timeline_applied = std::all_of(s.timeline.begin(), s.timeline.end(),
                                   [&](const TimelineEntry& e) { return e.step > last_->step || e.applied_by_all; });
  const StepRecord& last = *last_;
  const PoseSetpoint& target = setpoint_at(last.t);
  s.steps = last.step;
  s.t_final = last.t;
  s.final_position_error = (last.x.p() - target.p_W).norm();
  s.final_yaw_error_deg = angle_difference(yaw_of(last.x.n()), target.yaw) * kDegreesPerRadian;
  s.final_pitch_error_deg = angle_difference(pitch_of(last.x.n()), target.pitch) * kDegreesPerRadian;
  s.final_speed = last.x.v().norm();
  s.converged = s.final_position_error < kPositionTolerance && std::abs(s.final_yaw_error_deg) < kAngleToleranceDeg &&
                std::abs(s.final_pitch_error_deg) < kAngleToleranceDeg;

  const double end = last.t + scenario_->simulation.control_period;
  s.all_phases_settled = true;
  for (size_t k = 0; k < cuts_.size() && cuts_[k].time <= last.t; ++k) {
    PhaseSummary phase;
    if (k == current_) {  // the phase the run ended in: its window closes now
      Accumulator a = accumulators_[k];
      const double phase_end = k + 1 < cuts_.size() ? std::min(cuts_[k + 1].time, end) : end;
      close_window(a, window_, phase_end);
      phase = summary_of(k, a);
      phase.end = phase_end;
    } else {
      phase = summary_of(k, accumulators_[k]);
      phase.end = k + 1 < cuts_.size() ? std::min(cuts_[k + 1].time, end) : end;
    }
    s.all_phases_settled = s.all_phases_settled && phase.settled;
    s.phases.push_back(phase);
  }

  const std::array<double, kVehicles> xi_star = equilibrium_integrators(scenario_->model, scenario_->control.vehicles);
  for (size_t j = 0; j < kVehicles; ++j) {
    s.vehicle[j] = vehicles_[j];
    s.vehicle[j].law = laws_[j];
    s.vehicle[j].xi_final = last.command[j].xi;
    if (laws_[j] == VehicleLaw::kBarsim) s.vehicle[j].xi_equilibrium = xi_star[j];
  }
  return s;
}

const char* law_name(VehicleLaw law) {
  switch (law) {
    case VehicleLaw::kBarsim:
      return "barsim";
    case VehicleLaw::kOwn:
      return "own";
    case VehicleLaw::kUnknown:
      break;
  }
  return "unknown";
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json vehicles = nlohmann::json::object();
  for (size_t j = 0; j < kVehicles; ++j) {
    const VehicleRunSummary& v = s.vehicle[j];
    // Under barsim's law only (null otherwise).
    nlohmann::json xi_star = nullptr, xi_error = nullptr;
    if (v.xi_equilibrium) {
      xi_star = *v.xi_equilibrium;
      xi_error = v.xi_final - *v.xi_equilibrium;
    }
    vehicles[std::to_string(j + 1)] = {{"law", law_name(v.law)},
                                       {"xi_final", v.xi_final},
                                       {"xi_equilibrium", xi_star},
                                       {"xi_error", xi_error},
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
                      {"target",
                       {{"position", {p.target.p_W(0), p.target.p_W(1), p.target.p_W(2)}},
                        {"yaw_deg", p.target.yaw * kDegreesPerRadian},
                        {"pitch_deg", p.target.pitch * kDegreesPerRadian},
                        {"normal_force_n", p.target.normal_force}}},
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
  for (const RunIncident& i : s.incidents) incidents.push_back(incident_json(i));
  nlohmann::json timeline = nlohmann::json::array();
  for (const TimelineEntry& e : s.timeline) {
    nlohmann::json applied = nlohmann::json::array();
    for (const AppliedEvent& a : e.applied) applied.push_back({{"by", a.by}, {"origin", a.origin}, {"step", a.step}});
    timeline.push_back({{"kind", e.kind},
                        {"sequence", e.sequence},
                        {"time_s", e.time},
                        {"label", e.label},
                        {"step", e.step},
                        {"applied", applied},
                        {"applied_by_all", e.applied_by_all}});
  }
  nlohmann::json rejected = nlohmann::json::array();
  for (const RejectedSample& r : s.rejected) {
    rejected.push_back({{"kind", r.kind},
                        {"sequence", r.sequence},
                        {"step", r.step},
                        {"by", r.by},
                        {"origin", r.origin},
                        {"reason", r.reason}});
  }
  return {{"scenario", s.scenario},
          {"status", s.status},
          {"incidents", incidents},
          {"timeline", timeline},
          {"timeline_applied", s.timeline_applied},
          {"rejected", rejected},
          {"steps", s.steps},
          {"t_final", s.t_final},
          {"final",
           {{"position_error_m", s.final_position_error},
            {"yaw_error_deg", s.final_yaw_error_deg},
            {"pitch_error_deg", s.final_pitch_error_deg},
            {"speed_m_s", s.final_speed}}},
          {"converged", s.converged},
          {"all_phases_settled", s.all_phases_settled},
          {"tolerances",
           {{"position_m", kPositionTolerance},
            {"angle_deg", kAngleToleranceDeg},
            {"steady_state_window_s", kSteadyStateWindow}}},
          {"max_constraint_residual", s.max_residual},
          {"vehicles", vehicles},
          {"phases", phases}};
}

std::string outcome_text(const nlohmann::json& summary) {
  return fmt::format("  final position error {:.4g} m, yaw error {:.4g} deg; converged: {}\n{}",
                     summary["final"]["position_error_m"].get<double>(),
                     summary["final"]["yaw_error_deg"].get<double>(), summary["converged"].get<bool>() ? "yes" : "no",
                     phases_table(summary));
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
