// The cables of the MCAP scene: straight when taut, the catenary of their
// length when slack (tools/mcap/cable_curve.hpp).
#include "tools/mcap/cable_curve.hpp"

#include <gtest/gtest.h>

namespace barsim::mcap {
namespace {

double polyline_length(const std::vector<Eigen::Vector3d>& points) {
  double length = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();
  return length;
}

TEST(CableCurve, ATautCableIsTheStraightLine) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d a(0.0, 0.0, 0.0), b(0.3, 0.2, 1.0);
  cable_curve(a, b, 1.45, true, points);
  EXPECT_EQ(points, (std::vector<Eigen::Vector3d>{a, b}));
  cable_curve(a, b, b.norm(), false, points);  // slack by its flag, but its ends are l apart
  EXPECT_EQ(points.size(), 2U);
}

TEST(CableCurve, ASlackCableIsACatenaryOfItsLengthBelowTheChord) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d a(0.0, 0.0, 0.4), b(0.6, 0.3, 1.1);
  const double length = 1.45;
  cable_curve(a, b, length, false, points);
  ASSERT_EQ(points.size(), static_cast<std::size_t>(kSlackCablePoints));
  EXPECT_EQ(points.front(), a);
  EXPECT_EQ(points.back(), b);
  // 24 points evenly spaced in arc length: the polygon's chords fall short of
  // the arcs by well under a millimetre at this curvature.
  EXPECT_NEAR(polyline_length(points), length, 2e-3);
  EXPECT_LT(polyline_length(points), length);
  const Eigen::Vector3d horizontal(b.x() - a.x(), b.y() - a.y(), 0.0);
  for (std::size_t k = 1; k + 1 < points.size(); ++k) {
    const double s = (points[k] - a).dot(horizontal) / horizontal.squaredNorm();  // along the chord, 0 to 1
    EXPECT_GT(s, 0.0);
    EXPECT_LT(s, 1.0);
    EXPECT_LT(points[k].z(), a.z() + s * (b.z() - a.z())) << k;  // below the straight line
    // in the vertical plane through a and b
    EXPECT_NEAR((points[k] - a).cross(horizontal).z(), 0.0, 1e-12);
  }
}

TEST(CableCurve, ACableStraightAboveItsAttachmentHangsDownFromBothEnds) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d a(0.1, 0.2, 0.4), b(0.1, 0.2, 1.2);
  cable_curve(a, b, 1.2, false, points);
  ASSERT_EQ(points.size(), 3U);
  EXPECT_NEAR(points[1].z(), 0.4 - 0.2, 1e-15);
  EXPECT_NEAR(polyline_length(points), 1.2, 1e-15);
}

}  // namespace
}  // namespace barsim::mcap
