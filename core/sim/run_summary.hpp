// summary.json of the run directory, built from the step records and the
// events (setpoints, disturbance pulses) alone, so the in-process and the
// distributed runs summarise the same way. The run is cut into phases at
// every event; each phase gets its settling time, overshoot, steady-state
// error, recovery time (after a pulse), minimum tensions, peak inputs and
// time in saturation.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"
#include "core/sim/step_record.hpp"

namespace barsim {

/// Tolerances for "the bar reached its setpoint" (2 cm, 2 deg).
inline constexpr double kPositionTolerance = 0.02;
inline constexpr double kAngleToleranceDeg = 2.0;
/// The steady-state error is the mean error over the last this-many seconds of a phase.
inline constexpr double kSteadyStateWindow = 1.0;

/// Bar yaw and pitch [rad] of a direction n = (cos th cos psi, cos th sin psi, sin th).
double yaw_of(const Vector3& n);
double pitch_of(const Vector3& n);
/// a - b wrapped to (-pi, pi].
double angle_difference(double a, double b);

/// Something that happened to the run rather than in the timeline: a
/// physical fault, a vehicle lost or rejoined, an agent refused.
struct RunIncident {
  std::int64_t step = 0;
  double t = 0.0;        ///< sim time [s]
  std::string kind;      ///< "fault", "lost", "rejoined", "refused"
  int vehicle = 0;       ///< 1 or 2, 0 when not about a vehicle
  double latency = 0.0;  ///< detection latency [s] (lost), else 0
  std::string message;
};

struct PhaseSummary {
  std::string kind;   ///< "start", "setpoint" or "disturbance"
  std::string label;
  double start = 0.0, end = 0.0;  ///< [s]
  PoseSetpoint target;            ///< in force during the phase
  bool settled = false;           ///< within tolerance from some time to the end of the phase
  std::optional<double> settling_time;   ///< [s] after the phase start (a pulse: the recovery time)
  double max_position_error = 0.0;       ///< [m]
  double max_angle_error_deg = 0.0;      ///< largest of the yaw and pitch errors
  std::optional<double> overshoot;       ///< [m] past the target along the move (setpoint moves only)
  std::optional<double> overshoot_percent;
  std::optional<double> overshoot_deg;   ///< past the target yaw (yaw steps only)
  double steady_state_position_error = 0.0;  ///< mean over the last kSteadyStateWindow [m]
  double steady_state_angle_error_deg = 0.0;
  std::array<double, 2> min_tension{};
  std::array<double, 2> peak_input{};
  std::array<double, 2> saturation_time{};   ///< [s] with any channel saturated
};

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
  bool all_phases_settled = false;
  std::array<VehicleRunSummary, 2> vehicle;
  std::vector<PhaseSummary> phases;
  std::vector<RunIncident> incidents;
};

class RunSummaryBuilder {
 public:
  /// The scenario (model, controllers, control period) must outlive the builder.
  explicit RunSummaryBuilder(const Scenario& scenario);
  void add_event(const SetpointEvent& e);
  void add_event(const DisturbanceEvent& e);
  void add_incident(const RunIncident& incident) { incidents_.push_back(incident); }
  /// Records every step (about 100 bytes each, for the phase analysis).
  void add(const StepRecord& record);
  RunSummary finish() const;

 private:
  struct Sample {
    double t;
    Vector3 p;
    Vector3 n;
    std::array<double, 2> tension;
    std::array<double, 2> input;
    std::array<bool, 2> saturated;
  };
  const PoseSetpoint& setpoint_at(double t) const;
  PhaseSummary summarise(const std::string& kind, const std::string& label, double start, double end,
                         const PoseSetpoint* previous) const;

  const Scenario* scenario_;
  std::vector<SetpointEvent> setpoints_;
  std::vector<DisturbanceEvent> disturbances_;
  std::vector<RunIncident> incidents_;
  std::vector<Sample> samples_;
  StepRecord last_;
  double max_residual_ = 0.0;
};

nlohmann::json to_json(const RunSummary& summary);

/// A printed table of the phases of a summary.json document, for the end of a run.
std::string phases_table(const nlohmann::json& summary);

}  // namespace barsim
