#include "tools/barsim/analysis_json.hpp"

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

nlohmann::json analysis_json(const StabilityReport& r) {
  nlohmann::json gains = nlohmann::json::object();
  for (int j = 0; j < kVehicles; ++j) gains[std::to_string(j + 1)] = gains_json(r.gains[j]);

  nlohmann::json conditions = nlohmann::json::array();
  for (const Condition& c : r.conditions) {
    conditions.push_back({{"name", c.name},
                          {"lhs", c.lhs},
                          {"rhs", c.rhs},
                          {"holds", c.holds},
                          {"margin", c.margin()},
                          {"equation", c.equation},
                          {"kind", c.kind}});
  }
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
      {"conditions", conditions},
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
