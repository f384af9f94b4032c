// Per-vehicle gains from base gains (companion eqs. 85a, 92a, 98, with the
// f_p,x of errata E6), the inverse relation, the stability conditions
// (companion eqs. 88, 94, 100, 55, 57) and the sign conditions of companion
// Remark 24.

#include "core/control/gain_design.hpp"

#include <algorithm>
#include <cmath>

namespace barsim {
namespace {

/// d_j l_j / (d1 l1 - d2 l2), the weight of vehicle j in (85) and (92a).
double lever(const Model& model, int j) {
  return model.d(j) * model.l(j) / (model.d(0) * model.l(0) - model.d(1) * model.l(1));
}

/// The bracket of (92a) without its gain-dependent part: kp_psi^j = yaw_weight_j * (a + b kp_y).
double yaw_weight(const Model& model, int j) { return model.d(j) * model.l(j) / (model.d(0) - model.d(1)); }

double vertical_share(const MotionConstants& c, int j) {
  return 2.0 * (j == 0 ? c.delta_z1 : c.delta_z2) / (c.delta_z1 + c.delta_z2);
}

double relative_difference(double a, double b) {
  if (a == b) return 0.0;  // also two ideal attitude gains (both infinite)
  return std::abs(a - b) / std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

Condition greater_than(std::string key, std::string name, std::string equation, std::string kind, double lhs,
                       double rhs) {
  return Condition{std::move(name), std::move(equation), std::move(kind), lhs, rhs, lhs > rhs, true, std::move(key)};
}

Condition less_than(std::string key, std::string name, std::string equation, std::string kind, double lhs, double rhs) {
  return Condition{std::move(name), std::move(equation), std::move(kind), lhs, rhs, lhs < rhs, false, std::move(key)};
}

}  // namespace

double Condition::margin() const { return greater ? lhs - rhs : rhs - lhs; }

VehicleGainsPair design_gains(const Model& model, const BaseGains& b) {
  const MotionConstants c = motion_constants(model);
  const double l1 = model.l(0), l2 = model.l(1);
  const double d1 = model.d(0), d2 = model.d(1);
  const double dl = d1 * l1 - d2 * l2;
  const double cable_asymmetry = (l2 - l1) / (l1 * l2);
  VehicleGainsPair out;
  for (int j = 0; j < kVehicles; ++j) {
    VehicleGains& k = out[j];
    const double w = lever(model, j);
    k.kp_x = b.kp_x + w * c.f_p_x * c.delta_x;          // (85a)
    k.kd_x = b.kd_x + w * c.f_p_x / b.k_r * c.delta_x;  // (85a)
    k.kp_y = b.kp_y + w * c.f_p_y * c.delta_y;          // (92a)
    k.kd_y = b.kd_y + w * c.f_p_y / b.k_r * c.delta_y;  // (92a)
    k.kp_psi = yaw_weight(model, j) * ((d1 - d2) / dl * c.f_p_y * c.delta_y + cable_asymmetry * b.kp_y);
    k.kd_psi = yaw_weight(model, j) * ((d1 - d2) / dl * c.f_p_y / b.k_r * c.delta_y + cable_asymmetry * b.kd_y);
    const double share = vertical_share(c, j);  // (98)
    k.kp_z = share * b.kp_z;
    k.kd_z = share * b.kd_z;
    k.ki_z = share * b.ki_z;
    k.k_r = b.k_r;  // k_r^1 = k_r^2 = k_r
  }
  return out;
}

InferredBaseGains infer_base_gains(const Model& model, const VehicleGainsPair& gains) {
  const MotionConstants c = motion_constants(model);
  const VehicleGains& k = gains[0];
  const double w = lever(model, 0);
  BaseGains b;
  b.k_r = k.k_r;
  b.kp_x = k.kp_x - w * c.f_p_x * c.delta_x;
  b.kd_x = k.kd_x - w * c.f_p_x / b.k_r * c.delta_x;
  b.kp_y = k.kp_y - w * c.f_p_y * c.delta_y;
  b.kd_y = k.kd_y - w * c.f_p_y / b.k_r * c.delta_y;
  const double share = vertical_share(c, 0);
  b.kp_z = k.kp_z / share;
  b.kd_z = k.kd_z / share;
  b.ki_z = k.ki_z / share;

  const VehicleGainsPair designed = design_gains(model, b);
  double residual = 0.0;
  for (int j = 0; j < kVehicles; ++j) {
    const VehicleGains& a = gains[j];
    const VehicleGains& d = designed[j];
    for (auto [x, y] : {std::pair{a.kp_x, d.kp_x},
                        {a.kd_x, d.kd_x},
                        {a.kp_y, d.kp_y},
                        {a.kd_y, d.kd_y},
                        {a.kp_psi, d.kp_psi},
                        {a.kd_psi, d.kd_psi},
                        {a.kp_z, d.kp_z},
                        {a.kd_z, d.kd_z},
                        {a.ki_z, d.ki_z},
                        {a.k_r, d.k_r}}) {
      residual = std::max(residual, relative_difference(x, y));
    }
  }
  return {b, residual};
}

std::vector<Condition> design_conditions(const Model& model, const BaseGains& b) {
  const MotionConstants c = motion_constants(model);
  std::vector<Condition> out;
  if (!std::isinf(b.k_r)) {  // an ideal attitude loop (fully actuated) needs no bound on k_r
    out.push_back(greater_than("k_r", "k_r > kp_x/kd_x", "companion (88)", "stability", b.k_r, b.kp_x / b.kd_x));
    out.push_back(greater_than("k_r", "k_r > kp_y/kd_y", "companion (94)", "stability", b.k_r, b.kp_y / b.kd_y));
  }
  const bool integral = b.ki_z != 0.0;  // without integral action the vertical blocks are C2: no bound (100)
  if (integral) {
    out.push_back(less_than("ki_z", "ki_z < min(gamma_z, gamma_theta) kp_z kd_z", "companion (100)", "stability",
                            b.ki_z, std::min(c.gamma_z, c.gamma_theta) * b.kp_z * b.kd_z));
  }
  for (auto [name, value] : {std::pair{"kp_x", b.kp_x},
                             {"kd_x", b.kd_x},
                             {"kp_y", b.kp_y},
                             {"kd_y", b.kd_y},
                             {"kp_z", b.kp_z},
                             {"kd_z", b.kd_z},
                             {"ki_z", b.ki_z}}) {
    if (std::string_view(name) == "ki_z" && !integral) continue;
    out.push_back(greater_than(name, std::string(name) + " > 0", "companion (57), (55)", "stability", value, 0.0));
  }
  // Remark 24: both vehicles' gains positive iff the base gain exceeds
  // -f_p min_j(d_j l_j Delta / (d1 l1 - d2 l2)).
  const double low_x = std::min(lever(model, 0) * c.delta_x, lever(model, 1) * c.delta_x);
  const double low_y = std::min(lever(model, 0) * c.delta_y, lever(model, 1) * c.delta_y);
  out.push_back(greater_than("kp_x", "kp_x > -f_p,x min_j(w_j Delta_x) (both kp_x^j > 0)", "companion Remark 24",
                             "sign", b.kp_x, -c.f_p_x * low_x));
  out.push_back(greater_than("kd_x", "kd_x > -f_p,x/k_r min_j(w_j Delta_x) (both kd_x^j > 0)", "companion Remark 24",
                             "sign", b.kd_x, -c.f_p_x / b.k_r * low_x));
  out.push_back(greater_than("kp_y", "kp_y > -f_p,y min_j(w_j Delta_y) (both kp_y^j > 0)", "companion Remark 24",
                             "sign", b.kp_y, -c.f_p_y * low_y));
  out.push_back(greater_than("kd_y", "kd_y > -f_p,y/k_r min_j(w_j Delta_y) (both kd_y^j > 0)", "companion Remark 24",
                             "sign", b.kd_y, -c.f_p_y / b.k_r * low_y));
  return out;
}

AsymmetryReport asymmetry_report(const Model& model) {
  const MotionConstants c = motion_constants(model);
  ModelParameters swapped = model.parameters();
  std::swap(swapped.vehicle[0].mass, swapped.vehicle[1].mass);
  const MotionConstants cs = motion_constants(Model(swapped));

  AsymmetryReport r;
  r.delta_x = c.delta_x;
  r.delta_y = c.delta_y;
  r.delta_x_swapped = cs.delta_x;
  r.delta_y_swapped = cs.delta_y;
  const double m1 = model.m_vehicle(0), m2 = model.m_vehicle(1);
  const double l1 = model.l(0), l2 = model.l(1);
  r.heavier_on_shorter = (m1 - m2) * (l1 - l2) < 0.0;
  const double tolerance = 1e-12 * std::max(1.0, std::abs(cs.delta_x));
  if (std::abs(std::abs(c.delta_x) - std::abs(cs.delta_x)) <= tolerance) {
    r.reading = std::abs(c.delta_x) <= tolerance ? "good" : "neutral";
  } else {
    r.reading = std::abs(c.delta_x) < std::abs(cs.delta_x) ? "good" : "bad";
  }
  return r;
}

}  // namespace barsim
