// summary.json's phases, verdicts and statistics, streamed from the step
// records: no equation (it reports xi_j* from core/control).

#include "core/run/run_summary.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/control/integral_equilibrium.hpp"
#include "core/model/units.hpp"

namespace barsim {

namespace {

template <typename T>
nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// summary.json's "convergence": the verdict on the run's last window, why, and its worst deviation.
nlohmann::json convergence_json(const RunSummary& s) {
  return {{"converged", s.converged},
          {"judged", s.convergence_judged},
          {"reason", s.convergence_reason},
          {"window_s", {s.window_start, s.window_end}},
          {"worst", s.window_worst ? deviation_json(*s.window_worst) : nlohmann::json(nullptr)},
          {"outside", s.window_worst ? bands_left(*s.window_worst, s.bands) : std::vector<std::string>{}}};
}

}  // namespace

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

void RunSummaryBuilder::accumulate(Accumulator& a, const Cut& cut, double t, const BarDeviation& d,
                                   const StepRecord& r) const {
  const PoseSetpoint& target = cut.target;
  a.reached = true;
  a.max_position_error = std::max(a.max_position_error, d.position);
  a.max_angle_error_deg = std::max(a.max_angle_error_deg, d.angle() * kDegreesPerRadian);
  if (cut.previous) {
    const Vector3 move = target.p_W - cut.previous->p_W;
    if (move.norm() > 1e-9)
      a.overshoot = std::max(a.overshoot.value_or(0.0), (r.x.p() - target.p_W).dot(move.normalized()));
    const double yaw_step = angle_difference(target.yaw, cut.previous->yaw);
    if (std::abs(yaw_step) > 1e-9) {
      a.overshoot_deg =
          std::max(a.overshoot_deg.value_or(0.0), std::copysign(1.0, yaw_step) * d.yaw * kDegreesPerRadian);
    }
  }
  if (!inside(d, scenario_->verdict)) {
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

void RunSummaryBuilder::close_window(Accumulator& a, size_t k, double end) const {
  for (const WindowSample& w : window_) {
    if (w.phase != k || w.t < end - scenario_->verdict.window - 1e-9) continue;
    a.steady_position += w.deviation.position;
    a.steady_angle += w.deviation.angle();
    ++a.steady_count;
  }
}

void RunSummaryBuilder::add(const StepRecord& r) {
  // The sample belongs to the latest phase that has started by its time.
  const size_t before = current_;
  while (current_ + 1 < cuts_.size() && cuts_[current_ + 1].time - 1e-12 <= r.t) ++current_;
  // The window still ends where the phase before did: its steady state is in it.
  if (current_ != before) close_window(accumulators_[before], before, cuts_[before + 1].time);
  const Cut& cut = cuts_[current_];
  const BarDeviation d = deviation_of(r.x, cut.target);
  accumulate(accumulators_[current_], cut, r.t, d, r);
  // The window is [t + h - window, t + h): each sample stands for its control period.
  window_.push_back({r.t, current_, d});
  const double start = r.t + scenario_->simulation.control_period - scenario_->verdict.window;
  while (window_.front().t < start - 1e-9) window_.pop_front();
  for (size_t j = 0; j < kVehicles; ++j) {
    VehicleRunSummary& v = vehicles_[j];
    v.min_tension = std::min(v.min_tension, r.tension[j]);
    v.peak_input = std::max(v.peak_input, r.command[j].u.norm());
    if (r.command[j].saturated != 0) ++v.saturated_steps;
  }
  max_residual_ = std::max(max_residual_, r.residual);
  cables_.add(r);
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

double RunSummaryBuilder::phase_end(size_t k, double end) const {
  return k + 1 < cuts_.size() ? std::min(cuts_[k + 1].time, end) : end;
}

PhaseSummary RunSummaryBuilder::summary_of(size_t k, const Accumulator& a, double end) const {
  const Cut& cut = cuts_[k];
  PhaseSummary s;
  s.kind = cut.kind;
  s.label = cut.label;
  s.start = cut.time;
  s.end = phase_end(k, end);
  s.target = cut.target;
  s.max_position_error = a.max_position_error;
  s.max_angle_error_deg = a.max_angle_error_deg;
  s.overshoot = a.overshoot;
  s.overshoot_deg = a.overshoot_deg;
  s.min_tension = a.min_tension;
  s.peak_input = a.peak_input;
  s.saturation_time = a.saturation_time;
  if (s.overshoot) s.overshoot_percent = 100.0 * *s.overshoot / (cut.target.p_W - cut.previous->p_W).norm();
  if (a.entered) s.settling_time = *a.entered - cut.time;
  s.judged = s.end - s.start >= scenario_->verdict.window - 1e-9;
  if (!s.judged) {
    s.not_judged = not_judged_reason(s.end - s.start, scenario_->verdict);
    return s;
  }
  s.settled = a.entered.has_value();
  if (a.steady_count > 0) {
    s.steady_state_position_error = a.steady_position / a.steady_count;
    s.steady_state_angle_error_deg = a.steady_angle / a.steady_count * kDegreesPerRadian;
  }
  return s;
}

void RunSummaryBuilder::judge_convergence(RunSummary& s, double end) const {
  const VerdictSettings& bands = scenario_->verdict;
  s.window_start = end - bands.window;
  s.window_end = end;
  const PhaseSummary& last = s.phases.back();
  s.convergence_judged = last.judged;
  if (!last.judged) {  // the window would span targets that differ: no verdict against either
    const std::string name = last.label.empty() ? "" : fmt::format("\"{}\", ", last.label);
    s.convergence_reason = fmt::format("{}: the run's last phase ({}from {:g} s) is shorter than the window",
                                       last.not_judged, name, last.start);
    return;
  }
  BarDeviation worst;
  for (const WindowSample& w : window_) {
    if (w.phase == current_) worst = worst_of(worst, w.deviation);
  }
  s.window_worst = worst;
  s.converged = inside(worst, bands);
  s.convergence_reason = s.converged ? fmt::format("inside every band through the last {:g} s window", bands.window)
                                     : outside_reason(worst, bands);
}

RunSummary RunSummaryBuilder::finish() const {
  RunSummary s;
  s.scenario = scenario_->name;
  s.bands = scenario_->verdict;
  s.max_residual = max_residual_;
  s.outcome.incidents = incidents_;
  s.rejected = rejected_;
  s.cables = cables_.finish();
  if (!last_) return s;
  s.timeline = timeline(last_->step);
  s.timeline_applied = std::all_of(s.timeline.begin(), s.timeline.end(),
                                   [&](const TimelineEntry& e) { return e.step > last_->step || e.applied_by_all; });
  const StepRecord& last = *last_;
  const BarDeviation final = deviation_of(last.x, setpoint_at(last.t));
  s.steps = last.step;
  s.t_final = last.t;
  s.final_position_error = final.position;
  s.final_yaw_error_deg = final.yaw * kDegreesPerRadian;
  s.final_pitch_error_deg = final.pitch * kDegreesPerRadian;
  s.final_speed = final.speed;

  const double end = last.t + scenario_->simulation.control_period;
  int judged = 0, settled = 0;
  for (size_t k = 0; k < cuts_.size() && cuts_[k].time <= last.t; ++k) {
    Accumulator a = accumulators_[k];
    if (k == current_) close_window(a, k, phase_end(k, end));  // the phase the run ended in: its window closes now
    s.phases.push_back(summary_of(k, a, end));
    judged += s.phases.back().judged ? 1 : 0;
    settled += s.phases.back().settled ? 1 : 0;
  }
  s.phases_not_judged = static_cast<int>(s.phases.size()) - judged;
  s.all_phases_settled = judged > 0 && settled == judged;
  judge_convergence(s, end);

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
                      {"judged", p.judged},
                      {"verdict", !p.judged   ? p.not_judged
                                  : p.settled ? "settled"
                                              : "never"},
                      {"settled", p.settled},
                      {"settling_time_s", optional_json(p.settling_time)},
                      {"max_position_error_m", p.max_position_error},
                      {"max_angle_error_deg", p.max_angle_error_deg},
                      {"overshoot_m", optional_json(p.overshoot)},
                      {"overshoot_percent", optional_json(p.overshoot_percent)},
                      {"overshoot_deg", optional_json(p.overshoot_deg)},
                      {"steady_state_position_error_m", optional_json(p.steady_state_position_error)},
                      {"steady_state_angle_error_deg", optional_json(p.steady_state_angle_error_deg)},
                      {"min_tension_N", p.min_tension},
                      {"peak_input_N", p.peak_input},
                      {"saturation_time_s", p.saturation_time}});
  }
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
  nlohmann::json document = {{"scenario", s.scenario},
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
                             {"convergence", convergence_json(s)},
                             {"all_phases_settled", s.all_phases_settled},
                             {"phases_not_judged", s.phases_not_judged},
                             {"tolerances", tolerances_json(s.bands)},
                             {"max_constraint_residual", s.max_residual},
                             {"vehicles", vehicles},
                             {"phases", phases},
                             {"cables", cables_json(s.cables)}};
  document.update(to_json(s.outcome));
  return document;
}

namespace {

/// "  cables: slack 0.3 s (cable 1), 0.328 s (cable 2); 2 snaps, 1.56 J lost\n", or "" when they never went slack.
std::string cables_line(const nlohmann::json& summary) {
  if (!summary.contains("cables")) return "";
  const nlohmann::json& c = summary["cables"];
  const auto& slack = c.at("slack_time_s");
  if (c.at("snap_count").get<std::int64_t>() == 0 && slack[0].get<double>() == 0.0 && slack[1].get<double>() == 0.0) {
    return "";
  }
  return fmt::format("  cables: slack {:.3g} s (cable 1), {:.3g} s (cable 2); {} snaps, {:.3g} J lost\n",
                     slack[0].get<double>(), slack[1].get<double>(), c.at("snap_count").get<std::int64_t>(),
                     c.at("energy_lost_J").get<double>());
}

}  // namespace

std::string outcome_text(const nlohmann::json& summary) {
  const nlohmann::json& convergence = summary.at("convergence");
  const int not_judged = summary.at("phases_not_judged").get<int>();
  const std::string unjudged = not_judged == 0 ? "" : fmt::format(" ({} not judged)", not_judged);
  return fmt::format(
      "  final position error {:.4g} m, yaw error {:.4g} deg, speed {:.4g} m/s\n"
      "  converged: {}: {}\n  every judged phase settled: {}{}\n{}{}",
      summary["final"]["position_error_m"].get<double>(), summary["final"]["yaw_error_deg"].get<double>(),
      summary["final"]["speed_m_s"].get<double>(), summary["converged"].get<bool>() ? "yes" : "no",
      convergence.at("reason").get<std::string>(), summary["all_phases_settled"].get<bool>() ? "yes" : "no", unjudged,
      cables_line(summary), phases_table(summary));
}

std::string phases_table(const nlohmann::json& summary) {
  const auto number = [](const nlohmann::json& v, const char* format) {
    return v.is_null() ? std::string("-") : fmt::format(fmt::runtime(format), v.get<double>());
  };
  std::string out = fmt::format("  {:<3} {:<11} {:<26} {:>7} {:>10} {:>9} {:>9} {:>9} {:>8} {:>8}\n", "", "phase",
                                "label", "start", "settling", "overshoot", "overshoot", "ss error", "min T", "peak u");
  out += fmt::format("  {:<3} {:<11} {:<26} {:>7} {:>10} {:>9} {:>9} {:>9} {:>8} {:>8}\n", "", "", "", "[s]", "[s]",
                     "[m]", "[deg]", "[m]", "[N]", "[N]");
  std::string notes;
  int k = 0;
  for (const nlohmann::json& p : summary.at("phases")) {
    ++k;
    const bool judged = p.at("judged").get<bool>();
    const std::string settling = !judged                       ? "not judged"
                                 : p.at("settled").get<bool>() ? number(p.at("settling_time_s"), "{:.2f}")
                                                               : "never";
    if (!judged) notes += fmt::format("  phase {}: {}\n", k, p.at("verdict").get<std::string>());
    const auto& tension = p.at("min_tension_N");
    const auto& input = p.at("peak_input_N");
    out += fmt::format("  {:<3} {:<11} {:<26} {:>7.2f} {:>10} {:>9} {:>9} {:>9} {:>8.2f} {:>8.2f}\n", k,
                       p.at("kind").get<std::string>(), p.at("label").get<std::string>().substr(0, 26),
                       p.at("start_s").get<double>(), settling, number(p.at("overshoot_m"), "{:.3f}"),
                       number(p.at("overshoot_deg"), "{:.2f}"), number(p.at("steady_state_position_error_m"), "{:.4f}"),
                       std::min(tension[0].get<double>(), tension[1].get<double>()),
                       std::max(input[0].get<double>(), input[1].get<double>()));
  }
  return out + notes;
}

}  // namespace barsim
