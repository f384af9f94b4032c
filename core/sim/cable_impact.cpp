// Snaps as impulses along the cables: no equation of the papers, which keep
// both cables taut (the inelastic-impact treatment of taut/slack cables in
// the aerial-transport literature, e.g. RotorTM), with
// Newton's restitution law solved jointly for both cables as a linear
// complementarity problem (cable_lcp.hpp).

#include "core/sim/cable_impact.hpp"

#include "core/model/constraints.hpp"
#include "core/sim/cable_lcp.hpp"

namespace barsim {

double separation_speed(const Model& model, const MechanicalState& x, int i) {
  const Vector3 e = cable_vector(model, x, i);
  return e.dot(cable_relative_velocity(model, x, i)) / e.norm();
}

void apply_cable_impulse(const Model& model, MechanicalState& x, int i, double impulse) {
  const Vector3 n_i = -cable_vector(model, x, i).normalized();  // from the attachment point to the vehicle
  const Vector3 on_bar = impulse * n_i;
  x.v() += on_bar / model.m();
  x.w() += model.d(i) * cross<double>(x.n(), on_bar) / model.J();
  x.v_vehicle(i) -= on_bar / model.m_vehicle(i);
}

double kinetic_energy(const Model& model, const MechanicalState& x) {
  return 0.5 * (model.m() * x.v().squaredNorm() + model.J() * x.w().squaredNorm() +
                model.m_vehicle(0) * x.v_vehicle(0).squaredNorm() + model.m_vehicle(1) * x.v_vehicle(1).squaredNorm());
}

SnapOutcome resolve_snap(const Model& model, MechanicalState& x, const std::array<bool, kVehicles>& at_length,
                         const SnapSettings& settings) {
  SnapOutcome outcome;
  CableLcp problem;
  problem.takes_part = at_length;
  std::array<double, kVehicles>& before = outcome.separation_before;
  for (int i = 0; i < kVehicles; ++i) before[i] = separation_speed(model, x, i);
  // K's column j: how much a unit impulse on cable j slows each cable's separation.
  for (int j = 0; j < kVehicles; ++j) {
    MechanicalState probe = x;
    apply_cable_impulse(model, probe, j, 1.0);
    for (int i = 0; i < kVehicles; ++i) problem.K[i][j] = before[i] - separation_speed(model, probe, i);
  }
  for (int i = 0; i < kVehicles; ++i) {
    const double e = before[i] >= settings.min_rebound_speed ? settings.restitution : 0.0;
    problem.q[i] = (1.0 + e) * before[i];
  }
  const double energy_before = kinetic_energy(model, x);
  outcome.impulse = solve_cable_lcp(problem);
  for (int i = 0; i < kVehicles; ++i) {
    if (outcome.impulse[i] > 0.0) apply_cable_impulse(model, x, i, outcome.impulse[i]);
  }
  for (int i = 0; i < kVehicles; ++i) outcome.separation_after[i] = separation_speed(model, x, i);
  outcome.energy_lost = energy_before - kinetic_energy(model, x);
  return outcome;
}

}  // namespace barsim
