// summary.json of the run directory, built from the step records alone, so
// the in-process and the distributed runs summarise the same way.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/sim/step_record.hpp"

namespace barsim {

/// Tolerances for "the bar reached its setpoint" (2 cm, 2 deg).
inline constexpr double kPositionTolerance = 0.02;
inline constexpr double kAngleToleranceDeg = 2.0;

struct VehicleRunSummary {
  double xi_final = 0.0;
  double xi_equilibrium = 0.0;  ///< xi_j* of the final setpoint (ERRATA 4 / companion 51)
  double min_tension = 0.0;     ///< smallest recorded tension [N]
  double peak_input = 0.0;      ///< largest |u_j| [N]
  std::int64_t saturated_steps = 0;
};

struct RunSummary {
  std::string scenario;
  std::string status = "completed";  ///< "completed", or why the run stopped
  std::int64_t steps = 0;            ///< last recorded step index
  double t_final = 0.0;
  double final_position_error = 0.0;  ///< |p - p*| [m]
  double final_yaw_error_deg = 0.0;
  double final_pitch_error_deg = 0.0;
  double final_speed = 0.0;           ///< |v| [m/s]
  double max_residual = 0.0;
  bool converged = false;             ///< within kPositionTolerance and kAngleToleranceDeg at the end
  std::array<VehicleRunSummary, 2> vehicle;
};

/// Bar yaw and pitch [rad] of a direction n = (cos th cos psi, cos th sin psi, sin th).
double yaw_of(const Vector3& n);
double pitch_of(const Vector3& n);
/// a - b wrapped to (-pi, pi].
double angle_difference(double a, double b);

class RunSummaryBuilder {
 public:
  /// The scenario must outlive the builder.
  explicit RunSummaryBuilder(const Scenario& scenario);
  void add(const StepRecord& record);
  RunSummary finish() const;

 private:
  const Scenario* scenario_;
  RunSummary summary_;
  StepRecord last_;
  bool any_ = false;
};

nlohmann::json to_json(const RunSummary& summary);

}  // namespace barsim
