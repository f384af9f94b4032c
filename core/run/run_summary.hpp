// summary.json of the run directory, built from the step records and the
// scenario's timeline (setpoints, disturbance pulses) alone, so the
// in-process and the distributed runs summarise the same way. The run is cut
// into phases at every event; each phase gets its settling time, overshoot,
// steady-state error, recovery time (after a pulse), minimum tensions, peak
// inputs and time in saturation. The statistics are kept as the rows come
// (streaming): memory does not grow with the run's length, only with its
// number of events and with the rows of the steady-state window (at most
// kSteadyStateWindow / control_period).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/model/parameters.hpp"
#include "core/run/step_record.hpp"
#include "core/scenario/scenario.hpp"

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
  std::string kind;      ///< "fault", "lost", "rejoined", "refused", "rows lost"; "died" (barsim run)
  int vehicle = 0;       ///< 1 or 2, 0 when not about a vehicle
  double latency = 0.0;  ///< detection latency [s] (lost), else 0
  std::string message;
};
/// An incident as summary.json lists it.
nlohmann::json incident_json(const RunIncident& incident);

/// One event of the scenario's timeline and who applied it, when.
struct TimelineEntry {
  std::string kind;  ///< "setpoint" or "disturbance"
  std::uint32_t sequence = 0;
  double time = 0.0;
  std::string label;
  std::int64_t step = 0;  ///< the step it takes effect at (a pulse: the first step it acts in)
  std::vector<AppliedEvent> applied;
  /// Every process that should apply it did (both agents a setpoint, the plant a pulse); false if the run ended before
  /// its step.
  bool applied_by_all = false;
};

struct PhaseSummary {
  std::string kind;  ///< "start", "setpoint" or "disturbance"
  std::string label;
  double start = 0.0, end = 0.0;        ///< [s]
  PoseSetpoint target;                  ///< in force during the phase
  bool settled = false;                 ///< within tolerance from some time to the end of the phase
  std::optional<double> settling_time;  ///< [s] after the phase start (a pulse: the recovery time)
  double max_position_error = 0.0;      ///< [m]
  double max_angle_error_deg = 0.0;     ///< largest of the yaw and pitch errors
  std::optional<double> overshoot;      ///< [m] past the target along the move (setpoint moves only)
  std::optional<double> overshoot_percent;
  std::optional<double> overshoot_deg;       ///< past the target yaw (yaw steps only)
  double steady_state_position_error = 0.0;  ///< mean over the last kSteadyStateWindow [m]
  double steady_state_angle_error_deg = 0.0;
  std::array<double, kVehicles> min_tension{};
  std::array<double, kVehicles> peak_input{};
  std::array<double, kVehicles> saturation_time{};  ///< [s] with any channel saturated
};

/// Which law flew a vehicle, as far as the recording knows.
enum class VehicleLaw {
  kBarsim,   ///< barsim's law (paper eq. 12) with the scenario's gains and its integrator xi_j
  kOwn,      ///< a law of its own (a bridge's): barsim knows no integrator of it
  kUnknown,  ///< nobody described the vehicle (a bridge that publishes no barsim/vehicle)
};
/// "barsim", "own", "unknown".
const char* law_name(VehicleLaw law);

struct VehicleRunSummary {
  VehicleLaw law = VehicleLaw::kBarsim;
  double xi_final = 0.0;                 ///< the integrator the vehicle last reported
  std::optional<double> xi_equilibrium;  ///< xi_j* of the final setpoint (errata E4 / companion 51); barsim's law only
  double min_tension = 0.0;              ///< smallest recorded tension [N]
  double peak_input = 0.0;               ///< largest |u_j| [N]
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
  double final_speed = 0.0;  ///< |v| [m/s]
  double max_residual = 0.0;
  /// The bar within kPositionTolerance and kAngleToleranceDeg of the final
  /// setpoint at the end: judged on the bar alone, whatever law flew the vehicles.
  bool converged = false;
  bool all_phases_settled = false;
  std::array<VehicleRunSummary, kVehicles> vehicle;
  std::vector<PhaseSummary> phases;
  std::vector<RunIncident> incidents;
  std::vector<TimelineEntry> timeline;
  /// Every event due by the last step was applied by every process that should.
  bool timeline_applied = false;
  std::vector<RejectedSample> rejected;
};

class RunSummaryBuilder {
 public:
  /// The scenario (model, controllers, control period, timeline) must outlive the builder.
  explicit RunSummaryBuilder(const Scenario& scenario);
  void add_incident(const RunIncident& incident) { incidents_.push_back(incident); }
  void add_applied(const AppliedEvent& e) { applied_.push_back(e); }
  void add_rejected(const RejectedSample& r) { rejected_.push_back(r); }
  /// The law that flies vehicle index (0-based); kBarsim unless told.
  void set_law(std::size_t index, VehicleLaw law) { laws_.at(index) = law; }
  /// Takes the next step (in time order; steps may be missing).
  void add(const StepRecord& record);
  RunSummary finish() const;

 private:
  /// Where the run is cut into phases: at t = 0, at every later setpoint and at every pulse.
  struct Cut {
    double time;
    std::string kind, label;
    PoseSetpoint target;                   ///< in force during the phase
    std::optional<PoseSetpoint> previous;  ///< the setpoint before (a setpoint phase)
  };
  /// A phase's statistics so far.
  struct Accumulator {
    bool reached = false;           ///< a sample fell into it
    std::optional<double> entered;  ///< since when the bar has stayed within tolerance
    double max_position_error = 0.0;
    double max_angle_error_deg = 0.0;
    std::optional<double> overshoot;
    std::optional<double> overshoot_deg;
    std::array<double, kVehicles> min_tension{std::numeric_limits<double>::infinity(),
                                              std::numeric_limits<double>::infinity()};
    std::array<double, kVehicles> peak_input{};
    std::array<double, kVehicles> saturation_time{};
    double steady_position = 0.0, steady_angle = 0.0;  ///< sums over the window before the phase's end
    int steady_count = 0;
  };
  /// One sample of the current phase's last kSteadyStateWindow seconds.
  struct WindowSample {
    double t, position_error, angle_error_deg;
  };

  const PoseSetpoint& setpoint_at(double t) const;
  void accumulate(Accumulator& a, const Cut& cut, double t, double e_pos, double e_yaw_deg, double e_angle_deg,
                  const StepRecord& r) const;
  /// The steady-state sums of a phase ending at `end`, from the window.
  static void close_window(Accumulator& a, const std::deque<WindowSample>& window, double end);
  PhaseSummary summary_of(size_t phase, const Accumulator& a) const;
  /// The scenario's events with who applied them.
  std::vector<TimelineEntry> timeline(std::int64_t last_step) const;

  const Scenario* scenario_;
  std::vector<Cut> cuts_;                  ///< sorted by time
  std::vector<Accumulator> accumulators_;  ///< one per cut
  size_t current_ = 0;                     ///< the phase of the newest sample
  std::deque<WindowSample> window_;        ///< of the current phase
  std::vector<RunIncident> incidents_;
  std::vector<AppliedEvent> applied_;
  std::vector<RejectedSample> rejected_;
  std::optional<StepRecord> last_;
  double max_residual_ = 0.0;
  std::array<VehicleRunSummary, kVehicles> vehicles_;
  std::array<VehicleLaw, kVehicles> laws_{VehicleLaw::kBarsim, VehicleLaw::kBarsim};
};

nlohmann::json to_json(const RunSummary& summary);

/// A printed table of the phases of a summary.json document, for the end of a run.
std::string phases_table(const nlohmann::json& summary);
/// What `barsim sim` and `barsim run` print after a completed run: the final
/// errors, whether it converged, and the phases table.
std::string outcome_text(const nlohmann::json& summary);

}  // namespace barsim
