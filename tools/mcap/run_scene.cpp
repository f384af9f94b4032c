// The scene of a row: the attachment points a_i = p + d_i n (paper Fig. 2),
// the setpoint's n* = (cos theta* cos psi*, cos theta* sin psi*, sin theta*)
// (paper Section VII), the cables from a_i to p_i (cable_curve.hpp).

#include "tools/mcap/run_scene.hpp"

#include <algorithm>
#include <cmath>

#include "core/model/equilibrium.hpp"
#include "tools/mcap/cable_curve.hpp"

namespace barsim::mcap {
namespace {

constexpr double kBarDiameter = 0.03;      // [m]
constexpr double kVehicleWidth = 0.44;     // [m] across, as barsim animate's cross of arms
constexpr double kVehicleHeight = 0.06;    // [m]
constexpr double kCableWidth = 0.008;      // [m]
constexpr double kArrowShaft = 0.015;      // [m] diameter
constexpr double kArrowHead = 0.04;        // [m] diameter
constexpr double kArrowHeadLength = 0.08;  // [m]
constexpr Color kBarColor{0.25F, 0.25F, 0.25F, 1.0F};
constexpr Color kCableColor{0.1F, 0.1F, 0.1F, 1.0F};
constexpr Color kSetpointColor{0.5F, 0.5F, 0.5F, 0.6F};
// matplotlib's tab:blue and tab:orange, the vehicles' colours in barsim animate.
constexpr std::array<Color, kVehicles> kVehicleColor{Color{0.12F, 0.47F, 0.71F, 1.0F}, Color{1.0F, 0.5F, 0.05F, 1.0F}};

std::size_t first_of(const TrajectoryTable& table, const std::string& name) { return table.column(name + "_x"); }

}  // namespace

RunScene::RunScene(const Scenario& scenario, const TrajectoryTable& table)
    : scenario_(scenario),
      t_(table.column("t")),
      p_(first_of(table, "p")),
      n_(first_of(table, "n")),
      columns_(table.columns().size()) {
  for (int i = 0; i < kVehicles; ++i) {
    const std::string id = std::to_string(i + 1);
    p_vehicle_[i] = first_of(table, "p" + id);
    r_[i] = first_of(table, "r" + id);
    taut_[i] = table.find("taut" + id);
  }
}

Pose RunScene::bar(std::span<const double> row) const {
  return {vector(row, p_), Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), vector(row, n_))};
}

Pose RunScene::vehicle(std::span<const double> row, int i) const {
  return {vector(row, p_vehicle_[i]), Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), vector(row, r_[i]))};
}

const SetpointEvent& RunScene::setpoint_at(double t) const {
  const auto& s = scenario_.setpoints;
  const auto after =
      std::upper_bound(s.begin(), s.end(), t, [](double x, const SetpointEvent& e) { return x < e.time; });
  return after == s.begin() ? s.front() : *(after - 1);
}

Pose RunScene::setpoint(std::span<const double> row) const {
  const PoseSetpoint& target = setpoint_at(row[t_]).setpoint;
  return {target.p_W,
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), bar_direction(target.yaw, target.pitch))};
}

Eigen::Vector3d RunScene::position_error(std::span<const double> row) const {
  return vector(row, p_) - setpoint_at(row[t_]).setpoint.p_W;
}

std::span<const Marker> RunScene::markers(std::span<const double> row) {
  const Model& model = scenario_.model;
  const Eigen::Vector3d p = vector(row, p_), n = vector(row, n_);
  const double d1 = model.d(0), d2 = model.d(1);
  markers_.clear();
  const Eigen::Quaterniond bar_axis = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n);
  markers_.push_back(Marker{"bar",
                            0,
                            MarkerType::kCylinder,
                            Pose{p + (d1 + d2) / 2.0 * n, bar_axis},
                            Eigen::Vector3d(kBarDiameter, kBarDiameter, std::abs(d1 - d2)),
                            kBarColor,
                            {}});
  for (int i = 0; i < kVehicles; ++i) {
    markers_.push_back(Marker{"vehicles",
                              i + 1,
                              MarkerType::kCube,
                              vehicle(row, i),
                              Eigen::Vector3d(kVehicleWidth, kVehicleWidth, kVehicleHeight),
                              kVehicleColor[i],
                              {}});
    const bool taut = taut_[i] == columns_ || row[taut_[i]] > 0.5;
    cable_curve(p + model.d(i) * n, vector(row, p_vehicle_[i]), model.l(i), taut, cables_[i]);
    markers_.push_back(Marker{"cables", i + 1, MarkerType::kLineStrip, Pose{}, Eigen::Vector3d(kCableWidth, 0.0, 0.0),
                              kCableColor, cables_[i]});
  }
  const SetpointEvent& target = setpoint_at(row[t_]);
  const Eigen::Vector3d n_star = bar_direction(target.setpoint.yaw, target.setpoint.pitch);
  setpoint_arrow_ = {target.setpoint.p_W + d2 * n_star, target.setpoint.p_W + d1 * n_star};
  markers_.push_back(Marker{"setpoint", 0, MarkerType::kArrow, Pose{},
                            Eigen::Vector3d(kArrowShaft, kArrowHead, kArrowHeadLength), kSetpointColor,
                            setpoint_arrow_});
  return markers_;
}

}  // namespace barsim::mcap
