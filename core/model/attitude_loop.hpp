// The vehicles' first-order attitude inner loop (paper eq. 6, companion 30b):
// the thrust direction r turns towards u/|u| with gain k_r.
#pragma once

#include "core/model/linalg.hpp"

namespace barsim {

/// r' = S(k_r S(r) u/|u|) r (paper eq. 6).
template <typename S>
Vec3<S> attitude_rate(double k_r, const Vec3<S>& r, const Vec3<S>& u) {
  const Vec3<S> u_dir = u / euclidean_norm(u);
  return cross<S>(S(k_r) * cross<S>(r, u_dir), r);
}

/// Exact solution of paper eq. 6 over dt with u held: r stays in the plane of
/// r0 and u/|u| and the angle alpha between them obeys
/// tan(alpha/2) = tan(alpha0/2) exp(-k_r dt). With c = cos(alpha0) and
/// w = r0 - c u_dir, tan(alpha0/2) = |w| / (1 + c), which gives the closed
/// form below without dividing by |w|. At alpha0 = pi (r0 = -u_dir, an
/// unstable equilibrium of eq. 6) r stays where it is.
Vector3 attitude_step(double k_r, const Vector3& r0, const Vector3& u, double dt);

}  // namespace barsim
