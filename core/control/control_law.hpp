// One vehicle's PID-like law: paper eq. 12, companion eqs. 36-37 and 43 for
// any desired yaw, bounded as in companion eq. 48, with the integral sign of
// errata E3 and the yaw-term sign of errata E5.
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

#include "core/control/gains.hpp"
#include "core/control/saturation.hpp"
#include "core/model/equilibrium.hpp"
#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// Everything one vehicle's law needs besides the state.
struct ControllerParameters {
  VehicleGains gains;
  SaturationLimits saturation;         ///< all infinite: the unsaturated law
  double bar_mass_estimate = 0.0;      ///< m_hat [kg]; 0 when the bar's mass is unknown
  double vehicle_mass_estimate = 0.0;  ///< the vehicle's own mass as its controller knows it [kg]
};

/// The setpoint-dependent part of the law, computed once per setpoint so that
/// the step loop does no trigonometry.
struct VehicleTarget {
  Matrix3 R = Matrix3::Identity();          ///< R_n* of companion eq. 35a (a rotation about e3 by yaw*)
  Vector3 n_star = kE1;                     ///< n*
  Vector3 p_target = Vector3::Zero();       ///< p_j,gamma of companion eq. 23c [m]
  Vector3 u_feedforward = Vector3::Zero();  ///< u_hat_j,gamma: eq. 22 with the estimated masses [N]
};

/// Throws std::invalid_argument when the setpoint asks for a vertical bar
/// (R_n* is undefined for n* = +-e3).
VehicleTarget make_vehicle_target(const Model& model, int j, const PoseSetpoint& setpoint,
                                  const ControllerParameters& parameters);

/// u_j(z) of companion eq. 48 (eq. 43 when every sigma is infinite), in the
/// world frame [N]:
///   u_hat_j - m_j R [kp sat(R'(p_j - p_j*)) + kd sat(R' v_j)]          (per axis)
///           + m_j d_j (kp_psi e3' S(n*) n + kd_psi sat(e3' w)) R e2     (errata E5)
///           - m_j sat(ki_z xi_j) e3                                     (errata E3)
/// For S = double, writes which channels are saturated if asked.
template <typename S>
Vec3<S> control_input(const Model& model, int j, const ControllerParameters& c, const VehicleTarget& t,
                      const MechanicalStateT<S>& x, const S& xi, unsigned* saturated = nullptr) {
  const VehicleGains& k = c.gains;
  const SaturationLimits& s = c.saturation;
  const Mat3<S> R = t.R.template cast<S>();
  const Vec3<S> e_p = R.transpose() * (x.p_vehicle(j) - lift<S>(t.p_target));
  const Vec3<S> e_v = R.transpose() * x.v_vehicle(j);
  const S yaw_error = cross<S>(lift<S>(t.n_star), x.n())(2);  // e3' S(n*) n
  const S yaw_rate = x.w()(2);                                // e3' w
  const S integral = S(k.ki_z) * xi;

  Vec3<S> pd_frame;  // the bracket of eq. 48, in the frame of R_n*
  pd_frame(0) = S(k.kp_x) * saturate(s.position_x, e_p(0)) + S(k.kd_x) * saturate(s.velocity_x, e_v(0));
  pd_frame(1) = S(k.kp_y) * saturate(s.position_y, e_p(1)) + S(k.kd_y) * saturate(s.velocity_y, e_v(1)) -
                S(model.d(j)) * (S(k.kp_psi) * yaw_error + S(k.kd_psi) * saturate(s.yaw_rate, yaw_rate));
  pd_frame(2) = S(k.kp_z) * saturate(s.position_z, e_p(2)) + S(k.kd_z) * saturate(s.velocity_z, e_v(2)) +
                saturate(s.integral, integral);

  if constexpr (std::is_same_v<S, double>) {
    if (saturated != nullptr) {
      // Each channel's argument, in the order of kSaturationChannels.
      const std::array<double, kSaturationChannels.size()> args{e_p(0), e_v(0), e_p(1),   e_v(1),
                                                                e_p(2), e_v(2), yaw_rate, integral};
      unsigned flags = 0;
      for (size_t b = 0; b < args.size(); ++b) {
        if (std::abs(args[b]) > s.*kSaturationChannels[b].member) flags |= 1u << b;
      }
      *saturated = flags;
    }
  }
  return lift<S>(t.u_feedforward) - S(model.m_vehicle(j)) * (R * pd_frame);
}

}  // namespace barsim
