// barsim analyze: what the theory says about a scenario's gains, checked
// against the projected Jacobian of the actual closed loop.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "core/analysis/stability_report.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/model/units.hpp"
#include "core/scenario/scenario.hpp"
#include "core/scenario/scenario_reader.hpp"
#include "core/study/sampled_study.hpp"
#include "core/study/timeline_stability.hpp"
#include "tools/barsim/analysis_json.hpp"
#include "tools/barsim/commands.hpp"
#include "tools/barsim/text_table.hpp"

namespace barsim::cli {
namespace {

std::string complex_text(std::complex<double> v) {
  if (v.imag() == 0.0) return number(v.real());
  return fmt::format("{} {} {}i", number(v.real()), v.imag() < 0 ? "-" : "+", number(std::abs(v.imag())));
}

/// Conjugate pairs printed once, as a +- b i.
std::string eigenvalues_text(const EigenvalueList& values) {
  std::vector<std::string> parts;
  for (const auto& v : values) {
    if (v.imag() < 0.0) continue;
    parts.push_back(v.imag() > 0.0 ? fmt::format("{} +- {}i", number(v.real()), number(v.imag())) : number(v.real()));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

void print_gains(const Scenario& s, const StabilityReport& r) {
  fmt::print("Gains in use ({}):\n", s.control.mode == GainMode::kDesigned
                                         ? "designed from the base gains, companion eqs. 85, 92a, 98"
                                         : "explicit per-vehicle gains");
  std::vector<std::string> header{"vehicle"};
  for (const GainKey<VehicleGains>& k : kVehicleGainKeys) header.emplace_back(k.key);
  TextTable t(header);
  for (int j = 0; j < kVehicles; ++j) {
    std::vector<std::string> row{std::to_string(j + 1)};
    for (const GainKey<VehicleGains>& k : kVehicleGainKeys) row.push_back(number(r.gains[j].*k.member));
    t.add_row(row);
  }
  fmt::print("{}", t.render());
  if (r.design_relation_residual > 1e-9) {
    fmt::print(
        "  note: these gains break the design relations by {} (relative); the coupling blocks below need "
        "not vanish\n",
        number(r.design_relation_residual));
  }
  fmt::print("\n");
}

void print_asymmetry(const StabilityReport& r) {
  const AsymmetryReport& a = r.asymmetry;
  fmt::print("Asymmetry (paper Remark 5, companion Remark 24):\n");
  fmt::print("  Delta_x = {}   (vehicles swapped: {})\n", number(a.delta_x), number(a.delta_x_swapped));
  fmt::print("  Delta_y = {}   (vehicles swapped: {})\n", number(a.delta_y), number(a.delta_y_swapped));
  fmt::print("  reading: {} asymmetry; the heavier vehicle hangs on the {} cable\n\n", a.reading,
             a.heavier_on_shorter ? "shorter" : "longer (or an equal)");
}

void print_conditions(const std::vector<ConditionCheck>& checks) {
  fmt::print("Conditions:\n");
  TextTable t({"condition", "lhs", "rhs", "margin", "holds", "kind", "source", "keys"});
  for (const ConditionCheck& check : checks) {
    const Condition& c = check.condition;
    t.add_row({c.name, number(c.lhs), number(c.rhs), number(c.margin()), c.holds ? "yes" : "NO", c.kind, c.equation,
               check.keys});
  }
  fmt::print("{}", t.render());
  for (const ConditionCheck& check : checks) {
    if (!check.advice.empty()) fmt::print("  to change: {}\n", check.advice);
  }
  fmt::print("\n");
}

/// Why the blocks of Theorem 29 do not apply to these vehicles.
std::string theorem_blocks_why_not(const StabilityReport& r) {
  std::vector<std::string> why;
  for (int j = 0; j < kVehicles; ++j) {
    if (fully_actuated(r.gains[j])) why.push_back(fmt::format("vehicle {} is fully actuated", j + 1));
    if (r.gains[j].ki_z == 0.0) why.push_back(fmt::format("vehicle {} has no integral action", j + 1));
  }
  return fmt::format("{}", fmt::join(why, ", "));
}

void print_blocks(const StabilityReport& r) {
  if (!r.theorem_blocks) {
    fmt::print(
        "Predicted blocks of Theorem 29 (companion eqs. 87, 93, 99): not compared: {} (they are for\n"
        "  under-actuated vehicles with integral action)\n\n",
        theorem_blocks_why_not(r));
    return;
  }
  fmt::print("Predicted blocks (companion eqs. 87, 93, 99) and their eigenvalues:\n");
  TextTable t({"motion", "block", "eigenvalues"});
  const char* formula[] = {"C3(gamma_z (ki_z, kp_z, kd_z))",          "C3(gamma_theta (ki_z, kp_z, kd_z))",
                           "Gamma5(q_x, (f_p,x, k_r), (kp_x, kd_x))", "Gamma3((f~_p,x, k_r), (kp_x, kd_x))",
                           "Gamma5(q_y, (f_p,y, k_r), (kp_y, kd_y))", "Gamma5(q_psi, (f_p,psi, k_r), (kp_y, kd_y))"};
  for (Motion m : kMotions) {
    const size_t k = static_cast<size_t>(m);
    t.add_row({std::string(motion_name(m)), formula[k], eigenvalues_text(r.block_eigenvalues[k])});
  }
  fmt::print("{}\n", t.render());
}

void print_jacobian(const StabilityReport& r) {
  fmt::print("Projected Jacobian of the closed loop at the equilibrium (paper eqs. 19-21, lambda = {}):\n",
             number(r.lambda));
  std::string line;
  for (size_t k = 0; k < r.jacobian_eigenvalues.size(); ++k) {
    line += fmt::format("{:>24}", complex_text(r.jacobian_eigenvalues[k]));
    if (k % 4 == 3) {
      fmt::print("  {}\n", line);
      line.clear();
    }
  }
  if (!line.empty()) fmt::print("  {}\n", line);
  fmt::print("\n");
  if (!r.theorem_blocks) {
    fmt::print("  complex step vs central differences (relative): {}\n", number(r.finite_difference_check));
    fmt::print("Hurwitz at the paper's equilibrium (theta* = 0, F* = 0): {} (largest real part {})\n",
               r.hurwitz ? "yes" : "NO", number(r.max_real_part));
    return;
  }
  TextTable t({"check", "value"});
  t.add_row({"max eigenvalue mismatch (relative, vs {-lambda x8} and the blocks)", number(r.max_eigenvalue_mismatch)});
  t.add_row({"max block mismatch (P A P^-1 vs predicted, relative)", number(r.max_block_mismatch)});
  t.add_row({"|F_x| (longitudinal coupling, paper eq. 24)", number(r.decomposition.F_x.norm())});
  t.add_row({"|F_y| (lateral coupling, eq. 28)", number(r.decomposition.F_y.norm())});
  t.add_row({"|F_z| (vertical coupling, eq. 29)", number(r.decomposition.F_z.norm())});
  t.add_row({"largest entry that must vanish structurally", number(r.decomposition.structural_residual)});
  t.add_row({"complex step vs central differences (relative)", number(r.finite_difference_check)});
  fmt::print("{}\n", t.render());
  fmt::print(
      "Hurwitz at the paper's equilibrium (theta* = 0, F* = 0): {} (largest real part {}); predicted blocks "
      "Hurwitz: {}\n",
      r.hurwitz ? "yes" : "NO", number(r.max_real_part), r.predicted_hurwitz ? "yes" : "NO");
}

/// The same vehicles and base gains with each vehicle on the other's cable
/// (paper Fig. 3 / companion Fig. 10), or why it cannot be analysed.
struct Swapped {
  std::optional<StabilityReport> report;
  std::string why_not;
};

Swapped analyze_swapped(const Scenario& s) {
  if (s.control.mode != GainMode::kDesigned) return {std::nullopt, "the gains are explicit, not designed"};
  ModelParameters p = s.model.parameters();
  std::swap(p.vehicle[0].mass, p.vehicle[1].mass);
  const Model swapped(p);
  const auto& c = s.control.vehicles;
  try {
    const auto controllers = designed_controllers(swapped, s.control.base, c[0].saturation, c[0].bar_mass_estimate,
                                                  {c[1].vehicle_mass_estimate, c[0].vehicle_mass_estimate},
                                                  {fully_actuated(c[1].gains), fully_actuated(c[0].gains)});
    return {analyze_stability(swapped, controllers, s.analysis_lambda), ""};
  } catch (const std::invalid_argument& e) {
    return {std::nullopt, e.what()};
  }
}

double sign_bound(const StabilityReport& r, const std::string& prefix) {
  for (const Condition& c : r.conditions) {
    if (c.kind == "sign" && c.name.rfind(prefix, 0) == 0) return c.rhs;
  }
  return 0.0;
}

void print_comparison(const StabilityReport& r, const Swapped& swapped) {
  fmt::print("Compared with the swapped pairing (each vehicle on the other's cable; paper Remark 5, Fig. 3):\n");
  if (!swapped.report) {
    fmt::print("  not analysed: {}\n\n", swapped.why_not);
    return;
  }
  const StabilityReport& w = *swapped.report;
  TextTable t({"quantity", "this pairing", "swapped"});
  t.add_row({"reading", r.asymmetry.reading, w.asymmetry.reading});
  t.add_row({"heavier vehicle on the shorter cable", r.asymmetry.heavier_on_shorter ? "yes" : "no",
             w.asymmetry.heavier_on_shorter ? "yes" : "no"});
  t.add_row({"|Delta_x|", number(std::abs(r.asymmetry.delta_x)), number(std::abs(w.asymmetry.delta_x))});
  t.add_row({"|Delta_y|", number(std::abs(r.asymmetry.delta_y)), number(std::abs(w.asymmetry.delta_y))});
  t.add_row({"smallest kp_x keeping both kp_x^j > 0", number(sign_bound(r, "kp_x")), number(sign_bound(w, "kp_x"))});
  t.add_row({"smallest kp_y keeping both kp_y^j > 0", number(sign_bound(r, "kp_y")), number(sign_bound(w, "kp_y"))});
  t.add_row({"|kp_x^1 - kp_x^2|", number(std::abs(r.gains[0].kp_x - r.gains[1].kp_x)),
             number(std::abs(w.gains[0].kp_x - w.gains[1].kp_x))});
  t.add_row({"|kp_y^1 - kp_y^2|", number(std::abs(r.gains[0].kp_y - r.gains[1].kp_y)),
             number(std::abs(w.gains[0].kp_y - w.gains[1].kp_y))});
  t.add_row({"largest real part", number(r.max_real_part), number(w.max_real_part)});
  fmt::print("{}", t.render());
  fmt::print(
      "  With designed gains both pairings have the same decoupled blocks (Theorem 29); a bad asymmetry needs\n"
      "  larger, more different gains per vehicle to get there and a larger base kp to keep them positive.\n\n");
}

/// The scenario with the options' overrides of setpoint --setpoint (default
/// 1); UsageError when there is no such setpoint or its equilibrium cannot be
/// held by cables.
Scenario with_overrides(ScenarioSpec s, const AnalyzeOptions& o) {
  const int k = o.setpoint.value_or(1);
  if (k > static_cast<int>(s.setpoints.size())) {
    throw dds::UsageError(
        fmt::format("--setpoint {}: the timeline of {} has {} setpoint(s)", k, s.source, s.setpoints.size()));
  }
  PoseSetpoint& sp = s.setpoints[static_cast<size_t>(k - 1)].setpoint;
  if (o.pitch_deg) sp.pitch = *o.pitch_deg * kRadiansPerDegree;
  if (o.normal_force) sp.normal_force = *o.normal_force;
  if (const auto problem = equilibrium_problem(s.model, sp)) {
    throw dds::UsageError(fmt::format("setpoint {}: {}", k, *problem));
  }
  return compile_scenario(s);
}

/// --setpoint, --pitch-deg and --normal-force narrow the verdict to one setpoint.
std::optional<std::uint32_t> narrowed_to(const AnalyzeOptions& o) {
  if (!o.setpoint && !o.pitch_deg && !o.normal_force) return std::nullopt;
  return static_cast<std::uint32_t>(o.setpoint.value_or(1));
}

/// Where the true loop holds the bar when the controllers' belief is wrong.
void print_true_loop(const TimelineStability& timeline) {
  fmt::print(
      "  The controllers believe in [control.believed], the plant flies [world]; the true loop holds the bar:\n");
  for (const SetpointStability& s : timeline.setpoints) {
    fmt::print("    setpoint {}: {} m and {} deg off the setpoint\n", s.sequence, number(s.equilibrium.bar_offset),
               number(s.equilibrium.yaw_offset * kDegreesPerRadian));
  }
}

void print_timeline(const TimelineStability& timeline) {
  fmt::print("At each setpoint of the timeline (each linearised at its own equilibrium, companion eq. 23):\n");
  TextTable t({"setpoint", "time [s]", "label", "pitch [deg]", "F* [N]", "min T* [N]", "slowest eigenvalue [1/s]",
               "lowest damping", "verdict"});
  for (const SetpointStability& s : timeline.setpoints) {
    const EquilibriumStability& e = s.equilibrium;
    t.add_row({std::to_string(s.sequence), number(s.time), s.label, number(e.setpoint.pitch * kDegreesPerRadian),
               number(e.setpoint.normal_force), number(std::min(e.tension[0], e.tension[1])),
               complex_text(s.slowest().eigenvalue), number(s.lowest_damping_ratio()), s.verdict()});
  }
  fmt::print("{}", t.render());
  for (const std::string& w : timeline.warnings()) fmt::print("  warning: {}\n", w);
  if (timeline.believed_differs) print_true_loop(timeline);
  fmt::print("\n");
}

/// The last line of analyze: the verdict sim and run act on.
std::string verdict_line(const TimelineStability& timeline) {
  if (timeline.stable()) return timeline.verdict();
  return timeline.verdict() + "; sim and run refuse this file (--allow-unstable flies it)";
}

/// Whether the theory's blocks (computed at theta* = 0, F* = 0) are this equilibrium's.
bool at_the_papers_case(const PoseSetpoint& sp) { return sp.pitch == 0.0 && sp.normal_force == 0.0; }

void print_companion(const EquilibriumStability& e) {
  if (!e.companion) {
    fmt::print(
        "  companion Sections VI-E, VI-F: not compared: {} (they predict blocks for symmetric, fully-actuated\n"
        "  vehicles without integral action, at a non-zero pitch or a non-zero normal force, not both)\n\n",
        e.companion_why_not);
    return;
  }
  const SectionComparison& c = *e.companion;
  fmt::print("  companion Section {} (P A P^-1 of eq. {}, at p* = 0, yaw* = 0):\n", c.section,
             c.section == "VI-E" ? "102" : "105");
  TextTable t({"block", "prediction", "kind", "mismatch (relative)", "eigenvalues"});
  for (const BlockComparison& b : c.blocks) {
    t.add_row({b.name, b.equation, b.exact ? "exact" : "leading order in r", number(b.mismatch),
               eigenvalues_text(sorted_eigenvalues(b.actual))});
  }
  fmt::print("{}", t.render());
  fmt::print("  largest entry that must vanish between the motions: {}; constraint block vs -lambda I: {}\n\n",
             number(c.structural_residual), number(c.constraint_block_residual));
}

void print_equilibrium(const Model& model, int number_of_setpoint, const StabilityReport& r,
                       const EquilibriumStability& e) {
  const PoseSetpoint& sp = e.setpoint;
  fmt::print("At the equilibrium of setpoint {} (companion eq. 23: pitch {} deg, normal force {} N, r = {}):\n",
             number_of_setpoint, number(sp.pitch * kDegreesPerRadian), number(sp.normal_force),
             number(sp.normal_force / (model.m() * model.g() / 2.0)));
  fmt::print("  cable tensions {} N and {} N; |Z^cl(z_gamma)| = {}\n", number(e.tension[0]), number(e.tension[1]),
             number(e.equilibrium_residual));
  if (at_the_papers_case(sp) && r.theorem_blocks) {
    fmt::print("  theta* = 0 and F* = 0: the analysis above is this equilibrium's (companion Remark 13)\n\n");
    return;
  }
  fmt::print("  projected Jacobian eigenvalues ({} states in the loop): {}\n", e.jacobian_eigenvalues.size(),
             eigenvalues_text(e.jacobian_eigenvalues));
  fmt::print("  Hurwitz: {} (largest real part {})\n", e.hurwitz ? "yes" : "NO", number(e.max_real_part));
  print_companion(e);
}

nlohmann::json companion_json(const StabilityReport& r, const EquilibriumStability& e) {
  if (at_the_papers_case(e.setpoint) && r.theorem_blocks) {
    return {{"section", "VI-D"}, {"note", "the top-level blocks are this equilibrium's (companion Remark 13)"}};
  }
  if (!e.companion) return {{"section", nullptr}, {"not_compared", e.companion_why_not}};
  const SectionComparison& c = *e.companion;
  nlohmann::json blocks = nlohmann::json::array();
  for (const BlockComparison& b : c.blocks) {
    blocks.push_back({{"name", b.name},
                      {"equation", b.equation},
                      {"exact", b.exact},
                      {"mismatch", b.mismatch},
                      {"eigenvalues", eigenvalues_json(sorted_eigenvalues(b.actual))},
                      {"predicted_eigenvalues", eigenvalues_json(sorted_eigenvalues(b.predicted))}});
  }
  return {{"section", c.section},
          {"blocks", blocks},
          {"max_exact_mismatch", c.max_exact_mismatch},
          {"max_leading_order_mismatch", c.max_leading_order_mismatch},
          {"structural_residual", c.structural_residual},
          {"constraint_block_residual", c.constraint_block_residual}};
}

nlohmann::json equilibrium_json(const Model& model, int number_of_setpoint, const StabilityReport& r,
                                const EquilibriumStability& e) {
  nlohmann::json vehicles = nlohmann::json::array();
  for (int i = 0; i < kVehicles; ++i) {
    const Vector3 p = vehicle_target_position(model, e.setpoint, i);
    vehicles.push_back({p(0), p(1), p(2)});
  }
  return {{"setpoint", number_of_setpoint},
          {"pitch_deg", e.setpoint.pitch * kDegreesPerRadian},
          {"normal_force_n", e.setpoint.normal_force},
          {"normal_force_ratio", e.setpoint.normal_force / (model.m() * model.g() / 2.0)},
          {"tensions_n", {e.tension[0], e.tension[1]}},
          {"vehicle_positions_m", vehicles},
          {"equilibrium_residual", e.equilibrium_residual},
          {"finite_difference_check", e.finite_difference_check},
          {"jacobian_eigenvalues", eigenvalues_json(e.jacobian_eigenvalues)},
          {"hurwitz", e.hurwitz},
          {"max_real_part", e.max_real_part},
          {"predicted", companion_json(r, e)}};
}

/// The sampled loop's predictions at the setpoints the verdict covers. The
/// scenario has no latency, noise or mean wind yet: all zero.
SampledStudy sampled_predictions(const Scenario& s, const TimelineStability& timeline) {
  std::vector<PoseSetpoint> setpoints;
  std::vector<std::uint32_t> sequences;
  for (const SetpointStability& e : timeline.setpoints) {
    setpoints.push_back(e.equilibrium.setpoint);
    sequences.push_back(e.sequence);
  }
  return sampled_study(s, setpoints, sequences, imperfect_world(s));
}

nlohmann::json delay_margin_json(const SampledStudy& p) {
  const auto& steps = p.delay_margin_steps;
  return {{"steps", steps ? nlohmann::json(*steps) : nlohmann::json(nullptr)},
          {"seconds", steps ? nlohmann::json(*steps * p.period) : nlohmann::json(nullptr)},
          {"searched_up_to_steps", kDelayMarginCap}};
}

nlohmann::json wind_offset_json(const SampledStudy& p) {
  if (!p.worst_wind) return nullptr;
  return {{"position_m", p.worst_wind->position_m}, {"yaw_deg", p.worst_wind->yaw_rad * kDegreesPerRadian}};
}

nlohmann::json noise_response_json(const SampledStudy& p) {
  if (!p.noise_not_modelled.empty()) return {{"not_modelled", p.noise_not_modelled}};
  if (!p.worst_noise) return nullptr;
  return {{"position_std_m", p.worst_noise->position_std_m},
          {"yaw_std_deg", p.worst_noise->yaw_std_rad * kDegreesPerRadian},
          {"latency_steps", p.latency_steps}};
}

nlohmann::json sampled_loop_json(const SampledStudy& p) {
  nlohmann::json setpoints = nlohmann::json::array();
  for (const SetpointPredictions& e : p.setpoints) {
    setpoints.push_back(
        {{"setpoint", e.sequence},
         {"spectral_radius", e.delay.spectral_radius_without_latency},
         {"delay_margin_steps", e.delay.steps ? nlohmann::json(*e.delay.steps) : nlohmann::json(nullptr)}});
  }
  return {{"period_s", p.period}, {"latency_steps", p.latency_steps}, {"setpoints", setpoints}};
}

void print_sampled(const SampledStudy& p) {
  fmt::print(
      "Sampled closed loop (the laws at period {} s, thrust held, the plant continuous; worst over the "
      "setpoints):\n",
      number(p.period));
  if (p.delay_margin_steps == 0) {
    fmt::print("  delay margin: 0 (unstable without latency: spectral radius >= 1)\n");
  } else if (p.delay_margin_steps) {
    fmt::print("  delay margin: {} control periods ({} s) of measurement latency make it unstable\n",
               *p.delay_margin_steps, number(*p.delay_margin_steps * p.period));
  } else {
    fmt::print("  delay margin: none within {} control periods of latency\n", kDelayMarginCap);
  }
  if (p.worst_wind) {
    fmt::print("  steady offset under the mean wind's loads: {} m, yaw {} deg\n", number(p.worst_wind->position_m),
               number(p.worst_wind->yaw_rad * kDegreesPerRadian));
  } else {
    fmt::print("  steady offset under the mean wind's loads: none (the sampled loop is unstable)\n");
  }
  if (p.worst_noise) {
    fmt::print("  spread under measurement noise (latency {} steps): position std {} m, yaw std {} deg\n\n",
               p.latency_steps, number(p.worst_noise->position_std_m),
               number(p.worst_noise->yaw_std_rad * kDegreesPerRadian));
  } else if (!p.noise_not_modelled.empty()) {
    fmt::print("  spread under measurement noise: not predicted ({})\n\n", p.noise_not_modelled);
  } else {
    fmt::print("  spread under measurement noise: unbounded (the sampled loop is unstable)\n\n");
  }
}

}  // namespace

int analyze(const AnalyzeOptions& options) {
  const Scenario s = with_overrides(read_scenario(options.scenario), options);
  const TimelineStability timeline = analyze_timeline(s, narrowed_to(options));
  const StabilityReport& r = timeline.report;
  const int k = options.setpoint.value_or(1);
  const auto row = std::find_if(timeline.setpoints.begin(), timeline.setpoints.end(), [&](const SetpointStability& e) {
    return e.sequence == static_cast<std::uint32_t>(k);
  });
  const EquilibriumStability& at = row->equilibrium;
  const Swapped swapped = analyze_swapped(s);
  const SampledStudy sampled = sampled_predictions(s, timeline);
  if (options.json) {
    nlohmann::json j = analysis_json(r);
    j["scenario"] = s.name;
    j["conditions"] = conditions_json(timeline.conditions);
    j["swapped"] = swapped.report ? pairing_json(*swapped.report) : nlohmann::json({{"not_analysed", swapped.why_not}});
    j["equilibrium"] = equilibrium_json(s.model, k, r, at);
    j["timeline"] = timeline_json(timeline);
    j["sampled_loop"] = sampled_loop_json(sampled);
    j["delay_margin"] = delay_margin_json(sampled);
    j["wind_offset"] = wind_offset_json(sampled);
    j["noise_response"] = noise_response_json(sampled);
    fmt::print("{}\n", j.dump(2));
    return kExitOk;
  }
  fmt::print("Scenario: {} ({})\n", s.name, s.source);
  if (!s.description.empty()) fmt::print("  {}\n", s.description);
  fmt::print("\n");
  print_gains(s, r);
  print_asymmetry(r);
  print_comparison(r, swapped);
  print_conditions(timeline.conditions);
  print_blocks(r);
  print_jacobian(r);
  fmt::print("\n");
  print_equilibrium(s.model, k, r, at);
  print_timeline(timeline);
  print_sampled(sampled);
  fmt::print("Verdict: {}\n", verdict_line(timeline));
  return kExitOk;
}

}  // namespace barsim::cli
