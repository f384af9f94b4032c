// A stability map: the closed loop's analysis at the equilibrium of one
// setpoint, on a grid of two of the scenario's numbers (barsim map). Each
// point is the scenario with those numbers set, read with every check of
// the file; a point that cannot be analysed says why instead of a number.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/scenario_variation.hpp"

namespace barsim {

/// One axis: KEY=LO:HI:N, N >= 2 values from LO to HI.
struct MapAxis {
  std::string key;
  double lo = 0.0;
  double hi = 1.0;
  int n = 2;
  double value(int k) const { return lo + (hi - lo) * k / (n - 1); }
};

/// Throws ScenarioError naming what is wrong with the text.
MapAxis parse_map_axis(const std::string& text);

/// A map holds at most this many points (memory: about 200 bytes each).
inline constexpr long kMaxMapPoints = 1'000'000;

/// Keys of the setpoint analysed rather than of the file.
bool is_setpoint_key(const std::string& key);

struct MapPoint {
  double x = 0.0;
  double y = 0.0;
  std::string status = "ok";  ///< "ok", or why the point has no analysis
  bool hurwitz = false;
  double max_real_part = 0.0;
  std::vector<double> margins;  ///< per condition of StabilityMap::conditions() (NaN where it does not apply)
};

class StabilityMap {
 public:
  /// Throws ScenarioError when a key is not one of the scenario's or the setpoint's.
  StabilityMap(const ScenarioVariation& scenario, MapAxis x, MapAxis y, int setpoint);

  /// The analysis at one point of the plane.
  MapPoint evaluate(double x, double y) const;
  /// Every point, row by row (y outer), on `jobs` threads; `done` counts them as they finish.
  std::vector<MapPoint> evaluate_all(int jobs, std::atomic<int>* done = nullptr) const;

  const MapAxis& x() const { return x_; }
  const MapAxis& y() const { return y_; }
  /// The names of the conditions whose margins the points carry (the scenario's own).
  const std::vector<std::string>& conditions() const { return conditions_; }
  /// Where the scenario itself lies, for each axis the file gives a value for.
  std::optional<double> own_value(const MapAxis& axis) const;

 private:
  const ScenarioVariation& scenario_;
  MapAxis x_, y_;
  int setpoint_;
  std::vector<std::string> conditions_;
};

}  // namespace barsim
