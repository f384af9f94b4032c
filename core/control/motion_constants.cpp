// The constants of the decoupled motions at theta* = 0, F* = 0 (companion
// Section VI-D): longitudinal Delta_x, f_p,x, q_x (companion eqs. 85b, 87,
// errata E6), lateral Delta_y, f_p,y, q_y, f_p,psi, q_psi (companion eqs. 92b,
// 93), vertical Delta_z, gamma_z, gamma_theta (companion eqs. 97, 99, errata
// E8).

#include "core/control/motion_constants.hpp"

namespace barsim {

MotionConstants motion_constants(const Model& model) {
  const double g = model.g(), m = model.m(), J = model.J();
  const double m1 = model.m_vehicle(0), m2 = model.m_vehicle(1);
  const double l1 = model.l(0), l2 = model.l(1);
  const double d1 = model.d(0), d2 = model.d(1);
  const double dl = d1 * l1 - d2 * l2;            // > 0 or < 0, never 0 (d1 d2 < 0)
  const double inertia_ratio = -m * d1 * d2 / J;  // > 0
  const double weighted = d1 * d1 * l1 * l1 * m1 + d2 * d2 * l2 * l2 * m2;

  MotionConstants c;
  c.delta_x = m * (d1 * l1 * m1 + d2 * l2 * m2) / (m1 * m2 * dl);
  c.f_p_x = g * dl / ((d1 - d2) * l1 * l2);
  c.q_x = m * weighted / (m1 * m2 * dl * dl);
  c.f_p_delta = g * m * weighted / (l1 * l2 * m1 * m2 * (d1 - d2) * dl);

  c.delta_y = c.delta_x + inertia_ratio * (d1 - d2) * (l1 - l2) / dl;
  c.f_p_y = g / (l1 * l2) * dl / (d1 - d2);
  c.q_y = c.q_x + inertia_ratio * (-d1 * d2 * (l1 - l2) * (l1 - l2)) / (dl * dl);
  c.f_p_psi = inertia_ratio * c.f_p_y;
  c.q_psi = c.q_y / inertia_ratio;

  c.delta_z1 = -m2 * d2 * (J + d1 * m1 * (d1 - d2));
  c.delta_z2 = m1 * d1 * (J + d2 * m2 * (d2 - d1));
  c.gamma_theta = 1.0 / (1.0 + J * (d1 * m1 - d2 * m2) / (2.0 * (-d1 * d2) * m1 * m2 * (d1 - d2)));
  const double scale = d1 * d2 * (d1 - d2) * m1 * m2;
  c.gamma_z = c.gamma_theta * c.delta_z1 * c.delta_z2 / (scale * scale) /
              (1.0 + (m * (d1 * d1 * m1 + d2 * d2 * m2) + J * (m + m1 + m2)) / ((d1 - d2) * (d1 - d2) * m1 * m2));
  return c;
}

}  // namespace barsim
