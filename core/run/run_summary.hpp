// summary.json of the run directory, built from the step records and the
// scenario's timeline (setpoints, disturbance pulses) alone, so the
// in-process and the distributed runs summarise the same way. The run is cut
// into phases at every event; each phase gets its verdict (settled, never,
// or not judged), settling time, overshoot, steady-state error, recovery
// time (after a pulse), minimum tensions, peak inputs and time in
// saturation; the run gets its convergence verdict from its last window
// (verdict.hpp, docs/analysis.md), and its cables' slack intervals and snaps
// (cable_summary.hpp). The statistics are kept as the rows come
// (streaming): memory does not grow with the run's length, only with its
// number of events and with the rows of the window (at most
// [verdict] window / control_period, kMaxWindowSteps).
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
#include "core/run/cable_summary.hpp"
#include "core/run/run_outcome.hpp"
#include "core/run/step_record.hpp"
#include "core/run/verdict.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim {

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
  double start = 0.0, end = 0.0;  ///< [s]
  PoseSetpoint target;            ///< in force during the phase
  /// At least a window long: a shorter phase is not judged (not_judged says so) and not settled.
  bool judged = false;
  std::string not_judged;  ///< "not judged: 0.4 s left, the window is 3 s", or "" when judged
  bool settled = false;    ///< judged, and inside every band from some time to the end of the phase
  /// [s] after the phase start (a pulse: the recovery time): from then on inside every band
  std::optional<double> settling_time;
  double max_position_error = 0.0;   ///< [m]
  double max_angle_error_deg = 0.0;  ///< largest of the yaw and pitch errors
  std::optional<double> overshoot;   ///< [m] past the target along the move (setpoint moves only)
  std::optional<double> overshoot_percent;
  std::optional<double> overshoot_deg;                ///< past the target yaw (yaw steps only)
  std::optional<double> steady_state_position_error;  ///< mean over the phase's last window [m]; judged phases only
  std::optional<double> steady_state_angle_error_deg;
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
  /// Completed, with the incidents added: whoever ends the run sets the rest.
  RunOutcome outcome;
  std::int64_t steps = 0;  ///< last recorded step index
  double t_final = 0.0;
  double final_position_error = 0.0;  ///< |p - p*| [m]
  double final_yaw_error_deg = 0.0;
  double final_pitch_error_deg = 0.0;
  double final_speed = 0.0;  ///< |v| [m/s]
  double max_residual = 0.0;
  /// Every sample of the run's last window inside every band of the final
  /// setpoint: judged on the bar alone, whatever law flew the vehicles.
  bool converged = false;
  /// The final phase is at least a window long (else converged is false, and reason says why).
  bool convergence_judged = false;
  std::string convergence_reason;               ///< why converged is what it is, with the number
  double window_start = 0.0, window_end = 0.0;  ///< [s] the run's last window, t_final + h at its end
  std::optional<BarDeviation> window_worst;     ///< the largest deviation in it (judged runs only)
  /// Every judged phase settled (false when none was judged).
  bool all_phases_settled = false;
  int phases_not_judged = 0;
  VerdictSettings bands;
  std::array<VehicleRunSummary, kVehicles> vehicle;
  std::vector<PhaseSummary> phases;
  std::vector<TimelineEntry> timeline;
  /// Every event due by the last step was applied by every process that should.
  bool timeline_applied = false;
  std::vector<RejectedSample> rejected;
  /// The cables' slack intervals, snaps and totals, from every step's events.
  CableSummary cables;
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
  /// Every step's cable events so far (events.csv lists them).
  const CableSummaryBuilder& cables() const { return cables_; }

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
    std::optional<double> entered;  ///< since when the bar has stayed inside every band
    double max_position_error = 0.0;
    double max_angle_error_deg = 0.0;
    std::optional<double> overshoot;
    std::optional<double> overshoot_deg;
    std::array<double, kVehicles> min_tension{std::numeric_limits<double>::infinity(),
                                              std::numeric_limits<double>::infinity()};
    std::array<double, kVehicles> peak_input{};
    std::array<double, kVehicles> saturation_time{};
    double steady_position = 0.0, steady_angle = 0.0;  ///< sums over the window before the phase's end [m], [rad]
    int steady_count = 0;
  };
  /// One sample of the run's last window.
  struct WindowSample {
    double t;
    size_t phase;
    BarDeviation deviation;  ///< from that phase's target
  };

  const PoseSetpoint& setpoint_at(double t) const;
  void accumulate(Accumulator& a, const Cut& cut, double t, const BarDeviation& d, const StepRecord& r) const;
  /// The steady-state sums of phase k, ending at `end`, from the window.
  void close_window(Accumulator& a, size_t k, double end) const;
  /// The end of phase k in a run whose samples end at `end`.
  double phase_end(size_t k, double end) const;
  PhaseSummary summary_of(size_t phase, const Accumulator& a, double end) const;
  /// converged, its reason and the window's worst deviation.
  void judge_convergence(RunSummary& s, double end) const;
  /// The scenario's events with who applied them.
  std::vector<TimelineEntry> timeline(std::int64_t last_step) const;

  const Scenario* scenario_;
  std::vector<Cut> cuts_;                  ///< sorted by time
  std::vector<Accumulator> accumulators_;  ///< one per cut
  size_t current_ = 0;                     ///< the phase of the newest sample
  std::deque<WindowSample> window_;        ///< the last [verdict] window seconds of samples
  std::vector<RunIncident> incidents_;
  std::vector<AppliedEvent> applied_;
  std::vector<RejectedSample> rejected_;
  std::optional<StepRecord> last_;
  double max_residual_ = 0.0;
  CableSummaryBuilder cables_;
  std::array<VehicleRunSummary, kVehicles> vehicles_;
  std::array<VehicleLaw, kVehicles> laws_{VehicleLaw::kBarsim, VehicleLaw::kBarsim};
};

nlohmann::json to_json(const RunSummary& summary);

/// A printed table of the phases of a summary.json document, for the end of a run.
std::string phases_table(const nlohmann::json& summary);
/// What `barsim sim` and `barsim run` print after a completed run: the final
/// errors, whether it converged and why, whether the judged phases settled, and the phases table.
std::string outcome_text(const nlohmann::json& summary);

}  // namespace barsim
