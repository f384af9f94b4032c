// The points of a cable as the scene draws it: the straight line from the
// attachment point a to the vehicle at b when taut, else the catenary of the
// cable's length hanging between them (the curve barsim animate draws,
// tools/plot/barsim_sag.py, whose docstring derives it).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace barsim::mcap {

/// Points along a slack cable, evenly spaced in arc length.
inline constexpr int kSlackCablePoints = 24;

/// Fills `points` [m, world frame, z up] with the cable from a_W to b_W of
/// `length` [m]: two points when taut or when |b - a| >= length, else the
/// catenary (kSlackCablePoints points; three when b is straight above or
/// below a: down from both ends to the lowest point).
void cable_curve(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double length, bool taut,
                 std::vector<Eigen::Vector3d>& points);

}  // namespace barsim::mcap
