// Parameter sets and random states shared by the unit tests.
#pragma once

#include <random>

#include "core/control/control_law.hpp"
#include "core/control/gain_design.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/model/constraints.hpp"
#include "core/model/drag.hpp"
#include "core/model/parameters.hpp"
#include "core/sim/projection.hpp"

namespace barsim::test {

/// The paper's Section VII vehicles (ASTEC-Neo, Tarot FY680) and bar.
inline Model experiment_model() {
  ModelParameters p;
  p.g = 9.81;
  p.bar = {1.48, 0.28 * 4.0 / 12.0 + 2.0 * 0.6};
  p.vehicle[0] = {1, 2.22, 1.45, 1.0};
  p.vehicle[1] = {2, 3.53, 1.2, -1.0};
  return Model(p);
}

/// Paper Definition 1: m1 = m2, l1 = l2, d1 = -d2.
inline Model symmetric_model() {
  ModelParameters p;
  p.g = 9.81;
  p.bar = {1.48, 1.2933};
  p.vehicle[0] = {1, 2.5, 1.3, 1.0};
  p.vehicle[1] = {2, 2.5, 1.3, -1.0};
  return Model(p);
}

/// d1 != -d2, l1 != l2, m1 != m2, d1 > 0 > d2.
inline Model random_asymmetric_model(std::mt19937& rng) {
  std::uniform_real_distribution<double> mass(1.0, 5.0), length(0.6, 2.0), attach(0.3, 1.5), bar(0.5, 3.0);
  ModelParameters p;
  p.g = 9.81;
  p.bar = {bar(rng), bar(rng)};
  p.vehicle[0] = {1, mass(rng), length(rng), attach(rng)};
  p.vehicle[1] = {2, mass(rng), length(rng), -attach(rng)};
  return Model(p);
}

/// The base gains of the minimal scenario of docs/scenario.md (kp 1, kd 1.5, kp_z 2, kd_z 2.5, ki_z 0.5, k_r 4).
/// Drag of every kind: vehicle 1 linear, vehicle 2 quadratic, a 2 m bar.
inline DragSettings some_drag() {
  DragSettings d;
  d.vehicle[0] = {0.4, DragModel::kLinear};
  d.vehicle[1] = {0.25, DragModel::kQuadratic};
  d.bar_per_length = 0.3;
  d.bar_length = 2.0;
  return d;
}

inline BaseGains paper_base_gains() { return BaseGains{1.0, 1.5, 1.0, 1.5, 2.0, 2.5, 0.5, 4.0}; }

inline std::array<ControllerParameters, kVehicles> designed_controllers(const Model& model, const BaseGains& base,
                                                                        double bar_mass_estimate = 0.0) {
  return barsim::designed_controllers(model, base, SaturationLimits{}, bar_mass_estimate,
                                      {model.m_vehicle(0), model.m_vehicle(1)});
}

/// Both vehicles fully actuated (k_r infinite) without integral action, the
/// bar's mass known: the controllers of companion Sections VI-E and VI-F.
inline std::array<ControllerParameters, kVehicles> ideal_pd_controllers(const Model& model, BaseGains base) {
  base.ki_z = 0.0;
  return barsim::designed_controllers(model, base, SaturationLimits{}, model.m(),
                                      {model.m_vehicle(0), model.m_vehicle(1)}, {true, true});
}

inline Vector3 random_vector(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  return {normal(rng), normal(rng), normal(rng)};
}

inline Vector3 random_unit(std::mt19937& rng) { return random_vector(rng).normalized(); }

/// A pitch and a normal force whose equilibrium the cables hold (a tension
/// of at least a tenth of the weight each vehicle carries of the bar).
inline PoseSetpoint random_attainable_setpoint(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), pitch(-1.2, 1.2), ratio(-1.5, 3.0);
  for (;;) {
    const PoseSetpoint sp{random_vector(rng), angle(rng), pitch(rng), ratio(rng) * model.m() * model.g() / 2.0};
    if (equilibrium_cable(model, 0, sp).tension > 0.1 * model.m() * model.g() &&
        equilibrium_cable(model, 1, sp).tension > 0.1 * model.m() * model.g()) {
      return sp;
    }
  }
}

/// A random mechanical state on the constraint manifold, cables pointing up.
inline MechanicalState random_manifold_mechanical(const Model& model, std::mt19937& rng) {
  MechanicalState x;
  x.p() = random_vector(rng);
  x.n() = random_unit(rng);
  x.v() = random_vector(rng, 0.5);
  x.w() = random_vector(rng, 0.5);
  x.w() -= x.n() * x.n().dot(x.w());
  for (int i = 0; i < kVehicles; ++i) {
    Vector3 cable = random_unit(rng);
    cable(2) = std::abs(cable(2)) + 0.2;
    x.p_vehicle(i) = x.p() + model.d(i) * x.n() + model.l(i) * cable.normalized();
    x.v_vehicle(i) = random_vector(rng, 0.5);
  }
  project_velocities(model, x);
  return x;
}

/// A random full state on the manifold (unit thrust directions, random integrators).
inline SystemState random_manifold_state(const Model& model, std::mt19937& rng) {
  SystemState z;
  z.x.head<24>() = random_manifold_mechanical(model, rng).x;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < kVehicles; ++i) {
    Vector3 r = random_unit(rng);
    r(2) = std::abs(r(2)) + 0.5;
    z.r(i) = r.normalized();
    z.xi(i) = normal(rng);
  }
  return z;
}

}  // namespace barsim::test
