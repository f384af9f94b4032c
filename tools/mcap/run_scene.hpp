// What a run's MCAP file shows of each trajectory row: the poses of the bar
// and of the vehicles, and the markers of the 3D scene (the bar as a
// cylinder between its attachment points, each vehicle as a box normal to
// its thrust direction, the cables, sagging when slack, and the setpoint in
// force as an arrow), from the row and the scenario's geometry, as barsim
// animate draws them (docs/animation.md).
#pragma once

#include <array>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "tools/mcap/ros_messages.hpp"
#include "tools/mcap/trajectory_table.hpp"

namespace barsim::mcap {

class RunScene {
 public:
  /// The columns it reads (t, p_*, n_*, p1_*, p2_*, r1_*, r2_*, and taut1,
  /// taut2 when the file has them: taut throughout when not); throws
  /// std::runtime_error naming a missing column.
  RunScene(const Scenario& scenario, const TrajectoryTable& table);

  /// The bar's pose: its centre of mass p, its x axis along n (the
  /// rotation taking e1 to n by the smallest angle).
  Pose bar(std::span<const double> row) const;
  /// Vehicle i's (0 or 1) pose: at p_i, its z axis along its thrust
  /// direction r_i (the rotation taking e3 to r_i by the smallest angle).
  Pose vehicle(std::span<const double> row, int i) const;
  /// The setpoint in force at the row's time: at p*, its x axis along n*.
  Pose setpoint(std::span<const double> row) const;
  /// The bar's position error p - p* [m], world frame.
  Eigen::Vector3d position_error(std::span<const double> row) const;
  /// The row's markers, in the world frame; valid until the next call.
  std::span<const Marker> markers(std::span<const double> row);

 private:
  Eigen::Vector3d vector(std::span<const double> row, std::size_t first) const {
    return {row[first], row[first + 1], row[first + 2]};
  }
  /// The setpoint in force at time t [s]: the last one whose time is at most t.
  const SetpointEvent& setpoint_at(double t) const;

  const Scenario& scenario_;
  std::size_t t_, p_, n_;
  std::array<std::size_t, kVehicles> p_vehicle_{}, r_{}, taut_{};  ///< taut_: columns().size() when absent
  std::size_t columns_;
  std::vector<Marker> markers_;
  std::array<std::vector<Eigen::Vector3d>, kVehicles> cables_;
  std::array<Eigen::Vector3d, 2> setpoint_arrow_;
};

}  // namespace barsim::mcap
