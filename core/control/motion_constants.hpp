// Physical constants of the decoupled linear motions at the equilibrium with
// theta* = 0, F* = 0 (companion Section VI-D), with the corrections of
// errata E6 (longitudinal) and 8 (vertical).
#pragma once

#include "core/model/parameters.hpp"

namespace barsim {

struct MotionConstants {
  // Longitudinal (companion 85b, 87; errata E6).
  double delta_x = 0.0;    ///< asymmetry Delta_x (85b)
  double f_p_x = 0.0;      ///< g (d1 l1 - d2 l2) / ((d1 - d2) l1 l2) (errata E6)
  double q_x = 0.0;        ///< m (d1^2 l1^2 m1 + d2^2 l2^2 m2) / (m1 m2 (d1 l1 - d2 l2)^2) (errata E6)
  double f_p_delta = 0.0;  ///< f~_p,x of (87c)
  // Lateral (companion 92b, 93).
  double delta_y = 0.0;  ///< asymmetry Delta_y (92b)
  double f_p_y = 0.0;    ///< (93c)
  double q_y = 0.0;      ///< (93c)
  double f_p_psi = 0.0;  ///< (93d)
  double q_psi = 0.0;    ///< (93d)
  // Vertical (companion 97, 99; errata E8).
  double delta_z1 = 0.0;     ///< Delta_z,1 of (97)
  double delta_z2 = 0.0;     ///< Delta_z,2 of (97)
  double gamma_theta = 0.0;  ///< (99d)
  double gamma_z = 0.0;      ///< (99e)
};

MotionConstants motion_constants(const Model& model);

}  // namespace barsim
