// Per-vehicle gains from base gains (companion eqs. 85, 92a, 98 with the
// f_p,x of errata E6), the inverse relation for user-given per-vehicle gains,
// the stability conditions (88), (94), (100), and the asymmetry reading of
// paper Remark 5 / companion Remark 24.
#pragma once

#include <string>
#include <vector>

#include "core/control/gains.hpp"
#include "core/control/motion_constants.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

/// Gains that decouple the linear from the angular sub-motions (Theorem 29).
VehicleGainsPair design_gains(const Model& model, const BaseGains& base);

/// Base gains such that design_gains(base) reproduces the given gains as
/// closely as possible (read off vehicle 1), and the largest relative
/// difference between the given gains and design_gains(base): zero when the
/// given gains satisfy the design relations.
struct InferredBaseGains {
  BaseGains base;
  double relation_residual = 0.0;
};
InferredBaseGains infer_base_gains(const Model& model, const VehicleGainsPair& gains);

/// One condition of the theory, as "lhs > rhs" or "lhs < rhs".
struct Condition {
  std::string name;      ///< e.g. "k_r > kp_x/kd_x"
  std::string equation;  ///< where it comes from, e.g. "companion (88)"
  std::string kind;      ///< "stability" (needed by Theorem 29) or "sign" (Remark 24)
  double lhs = 0.0;
  double rhs = 0.0;
  bool holds = false;
  double margin() const;  ///< lhs - rhs for ">", rhs - lhs for "<" (positive when it holds)
  bool greater = true;    ///< true for "lhs > rhs"
  std::string key;        ///< the base gain on the left ("k_r", "ki_z", "kp_x", ...); empty for the input bound
};

/// Stability conditions (88), (94) (not when k_r is infinite: fully
/// actuated), (100) and positivity (neither for ki_z = 0, no integral
/// action) of the base gains,
/// then the sign conditions of Remark 24 for each designed gain.
std::vector<Condition> design_conditions(const Model& model, const BaseGains& base);

/// Remark 5 / Remark 24: the pairing is good when |Delta_x| is no larger than
/// with the two vehicles swapped (it is better for the heavier vehicle to hang
/// on the shorter cable).
struct AsymmetryReport {
  double delta_x = 0.0;
  double delta_y = 0.0;
  double delta_x_swapped = 0.0;  ///< Delta_x with the vehicles' masses exchanged
  double delta_y_swapped = 0.0;
  bool heavier_on_shorter = false;  ///< the heavier vehicle hangs on the shorter cable
  std::string reading;              ///< "good", "bad" or "neutral" (equal masses or cables)
};
AsymmetryReport asymmetry_report(const Model& model);

}  // namespace barsim
