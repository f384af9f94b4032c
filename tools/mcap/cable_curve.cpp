// The catenary z(x) = k cosh((x - x0) / k) + z0 of arc length l through a
// and b (Wikipedia, "Catenary", the parameters from the ends and the
// length): with h and v the horizontal and vertical distances from a to b,
// sqrt(l^2 - v^2) = 2 k sinh(h / (2 k)), solved for xi = h / (2 k) by
// bisection; the vertex at x0 = h / 2 - k atanh(v / l); points at arc length
// s from the vertex at x = x0 + k asinh(s / k), z - z0 = sqrt(k^2 + s^2).

#include "tools/mcap/cable_curve.hpp"

#include <algorithm>
#include <cmath>

namespace barsim::mcap {
namespace {

constexpr int kBisections = 60;     // halvings of xi's bracket: to the last bits of a double
constexpr double kStraight = 1e-9;  // a chord within this fraction of the length is straight

/// xi > 0 with sinh(xi) / xi = ratio (> 1): a bracket doubled up to it, then halved.
double solve_xi(double ratio) {
  const auto excess = [ratio](double xi) { return std::sinh(xi) / xi - ratio; };
  double low = 0.0, high = 1.0;
  while (excess(high) < 0.0) {
    low = high;
    high *= 2.0;
  }
  for (int k = 0; k < kBisections; ++k) {
    const double middle = (low + high) / 2.0;
    if (middle == low || middle == high) break;
    (excess(middle) < 0.0 ? low : high) = middle;
  }
  return (low + high) / 2.0;
}

}  // namespace

void cable_curve(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double length, bool taut,
                 std::vector<Eigen::Vector3d>& points) {
  points.clear();
  const Eigen::Vector3d chord = b_W - a_W;
  if (taut || chord.norm() >= length * (1.0 - kStraight)) {
    points = {a_W, b_W};
    return;
  }
  const double h = std::hypot(chord.x(), chord.y()), v = chord.z();
  if (h <= length * kStraight) {  // straight above or below: down from both ends
    Eigen::Vector3d bottom = (a_W + b_W) / 2.0;
    bottom.z() = std::min(a_W.z(), b_W.z()) - (length - std::abs(v)) / 2.0;
    points = {a_W, bottom, b_W};
    return;
  }
  const Eigen::Vector3d along(chord.x() / h, chord.y() / h, 0.0);
  const double xi = solve_xi(std::sqrt(length * length - v * v) / h);
  const double k = h / (2.0 * xi);
  const double x0 = h / 2.0 - k * std::atanh(v / length);
  const double s_a = -k * std::sinh(x0 / k);  // arc length from the vertex to a
  for (int j = 0; j < kSlackCablePoints; ++j) {
    const double s = s_a + length * j / (kSlackCablePoints - 1);
    const double x = x0 + k * std::asinh(s / k);
    // sqrt(k^2 + s^2) - sqrt(k^2 + s_a^2) without the difference of two large numbers
    const double z = (s - s_a) * (s + s_a) / (std::sqrt(k * k + s * s) + std::sqrt(k * k + s_a * s_a));
    points.push_back(a_W + x * along + z * Eigen::Vector3d::UnitZ());
  }
  points.front() = a_W;  // exact ends, not ends up to rounding
  points.back() = b_W;
}

}  // namespace barsim::mcap
