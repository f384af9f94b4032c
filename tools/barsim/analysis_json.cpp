#include "tools/barsim/analysis_json.hpp"

#include "core/model/units.hpp"

namespace barsim::cli {

nlohmann::json eigenvalues_json(const EigenvalueList& values) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : values) out.push_back({v.real(), v.imag()});
  return out;
}

namespace {

/// Every gain of a key table, by key.
template <typename Gains, size_t N>
nlohmann::json keyed_gains_json(const Gains& g, const std::array<GainKey<Gains>, N>& keys) {
  nlohmann::json out = nlohmann::json::object();
  for (const GainKey<Gains>& k : keys) out[std::string(k.key)] = g.*k.member;
  return out;
}

}  // namespace

nlohmann::json gains_json(const VehicleGains& k) { return keyed_gains_json(k, kVehicleGainKeys); }

nlohmann::json pairing_json(const StabilityReport& r) {
  nlohmann::json gains = nlohmann::json::object();
  for (int j = 0; j < kVehicles; ++j) gains[std::to_string(j + 1)] = gains_json(r.gains[j]);
  nlohmann::json sign = nlohmann::json::array();
  for (const Condition& c : r.conditions) {
    if (c.kind == "sign") sign.push_back({{"name", c.name}, {"lhs", c.lhs}, {"rhs", c.rhs}, {"holds", c.holds}});
  }
  return {{"delta_x", r.asymmetry.delta_x},
          {"delta_y", r.asymmetry.delta_y},
          {"reading", r.asymmetry.reading},
          {"heavier_on_shorter", r.asymmetry.heavier_on_shorter},
          {"gains", gains},
          {"sign_conditions", sign},
          {"hurwitz", r.hurwitz},
          {"max_real_part", r.max_real_part}};
}

nlohmann::json conditions_json(const std::vector<ConditionCheck>& conditions) {
  nlohmann::json out = nlohmann::json::array();
  for (const ConditionCheck& check : conditions) {
    const Condition& c = check.condition;
    out.push_back({{"name", c.name},
                   {"lhs", c.lhs},
                   {"rhs", c.rhs},
                   {"holds", c.holds},
                   {"margin", c.margin()},
                   {"equation", c.equation},
                   {"kind", c.kind},
                   {"keys", check.keys},
                   {"advice", check.advice.empty() ? nlohmann::json(nullptr) : nlohmann::json(check.advice)}});
  }
  return out;
}

namespace {

nlohmann::json mode_json(const ClosedLoopMode& m) {
  return {{"eigenvalue", {m.eigenvalue.real(), m.eigenvalue.imag()}},
          {"damping_ratio", m.damping_ratio},
          {"period_s", m.period ? nlohmann::json(*m.period) : nlohmann::json(nullptr)},
          {"motion", m.motion}};
}

nlohmann::json setpoint_json(const SetpointStability& s, bool believed_differs) {
  const EquilibriumStability& e = s.equilibrium;
  nlohmann::json poorly_damped = nlohmann::json::array();
  for (const ClosedLoopMode& m : e.modes) {
    if (m.poorly_damped()) poorly_damped.push_back(mode_json(m));
  }
  nlohmann::json j = {{"setpoint", s.sequence},
                      {"time_s", s.time},
                      {"label", s.label},
                      {"pitch_deg", e.setpoint.pitch * kDegreesPerRadian},
                      {"normal_force_n", e.setpoint.normal_force},
                      {"tensions_n", {e.tension[0], e.tension[1]}},
                      {"slowest_mode", mode_json(s.slowest())},
                      {"lowest_damping_ratio", s.lowest_damping_ratio()},
                      {"hurwitz", e.hurwitz},
                      {"max_real_part", e.max_real_part},
                      {"poorly_damped_modes", poorly_damped},
                      {"verdict", s.verdict()}};
  if (believed_differs) {
    j["true_loop_offset"] = {{"position_m", e.bar_offset}, {"yaw_deg", e.yaw_offset * kDegreesPerRadian}};
  }
  return j;
}

}  // namespace

nlohmann::json timeline_json(const TimelineStability& t) {
  nlohmann::json setpoints = nlohmann::json::array();
  for (const SetpointStability& s : t.setpoints) setpoints.push_back(setpoint_json(s, t.believed_differs));
  return {{"stable", t.stable()},
          {"verdict", t.verdict()},
          {"unstable_setpoints", t.unstable_setpoints()},
          {"max_real_part", t.max_real_part()},
          {"poor_damping_ratio", kPoorDampingRatio},
          {"warnings", t.warnings()},
          {"setpoints", setpoints}};
}

nlohmann::json analysis_json(const StabilityReport& r) {
  nlohmann::json gains = nlohmann::json::object();
  for (int j = 0; j < kVehicles; ++j) gains[std::to_string(j + 1)] = gains_json(r.gains[j]);

  nlohmann::json blocks = nullptr;
  if (r.theorem_blocks) {
    blocks = nlohmann::json::object();
    for (Motion m : kMotions) {
      blocks[std::string(motion_name(m))] = eigenvalues_json(r.block_eigenvalues[static_cast<size_t>(m)]);
    }
  }
  nlohmann::json actuation = nlohmann::json::object();
  for (int j = 0; j < kVehicles; ++j) actuation[std::to_string(j + 1)] = fully_actuated(r.gains[j]) ? "full" : "under";
  const auto if_blocks = [&](nlohmann::json value) { return r.theorem_blocks ? value : nlohmann::json(nullptr); };
  const MotionConstants& c = r.constants;
  return {
      {"gains", gains},
      {"actuation", actuation},
      {"base_gains", keyed_gains_json(r.base, kBaseGainKeys)},
      {"design_relation_residual", r.design_relation_residual},
      {"asymmetry",
       {{"delta_x", r.asymmetry.delta_x},
        {"delta_y", r.asymmetry.delta_y},
        {"delta_x_swapped", r.asymmetry.delta_x_swapped},
        {"delta_y_swapped", r.asymmetry.delta_y_swapped},
        {"heavier_on_shorter", r.asymmetry.heavier_on_shorter},
        {"reading", r.asymmetry.reading}}},
      {"constants",
       {{"f_p_x", c.f_p_x},
        {"q_x", c.q_x},
        {"f_p_delta", c.f_p_delta},
        {"f_p_y", c.f_p_y},
        {"q_y", c.q_y},
        {"f_p_psi", c.f_p_psi},
        {"q_psi", c.q_psi},
        {"gamma_z", c.gamma_z},
        {"gamma_theta", c.gamma_theta},
        {"delta_z1", c.delta_z1},
        {"delta_z2", c.delta_z2}}},
      {"xi_equilibrium", {r.xi_equilibrium[0], r.xi_equilibrium[1]}},
      {"blocks", blocks},
      {"theorem_blocks", r.theorem_blocks},
      {"predicted_hurwitz", if_blocks(r.predicted_hurwitz)},
      {"jacobian_eigenvalues", eigenvalues_json(r.jacobian_eigenvalues)},
      {"max_eigenvalue_mismatch", if_blocks(r.max_eigenvalue_mismatch)},
      {"max_block_mismatch", if_blocks(r.max_block_mismatch)},
      {"coupling", if_blocks({{"F_x", r.decomposition.F_x.norm()},
                              {"F_y", r.decomposition.F_y.norm()},
                              {"F_z", r.decomposition.F_z.norm()},
                              {"structural", r.decomposition.structural_residual}})},
      {"finite_difference_check", r.finite_difference_check},
      {"lambda", r.lambda},
      {"hurwitz", r.hurwitz},
      {"max_real_part", r.max_real_part},
  };
}

}  // namespace barsim::cli
