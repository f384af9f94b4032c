// The exact step of the attitude inner loop of paper (Pereira, Roque,
// Dimarogonas, ICRA 2018) eq. 6 with u held.

#include "core/model/attitude_loop.hpp"

#include <cmath>

namespace barsim {

Vector3 attitude_step(double k_r, const Vector3& r0, const Vector3& u, double dt) {
  const Vector3 u_dir = u / u.norm();
  const double c = r0.dot(u_dir);
  if (1.0 + c <= 0.0) return r0;
  const Vector3 w = r0 - c * u_dir;  // |w| = sin(alpha0)
  const double decay = std::exp(-k_r * dt);
  const double t = w.norm() / (1.0 + c) * decay;  // tan(alpha/2)
  const double denominator = 1.0 + t * t;
  // r = u_dir cos(alpha) + (w/|w|) sin(alpha), with sin(alpha)/|w| = 2 decay / ((1+c)(1+t^2)).
  const Vector3 r = u_dir * ((1.0 - t * t) / denominator) + w * (2.0 * decay / ((1.0 + c) * denominator));
  return r / r.norm();
}

}  // namespace barsim
