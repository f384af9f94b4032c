// Writes a run directory (docs/runtime.md): trajectory.csv, events.csv,
// summary.json and scenario.toml (the scenario file the run was made from),
// from step records. `barsim sim` feeds it from the in-process loop and the
// distributed recorder feeds it from the topics.
#pragma once

#include <filesystem>
#include <vector>

#include "core/run/run_summary.hpp"
#include "core/run/trajectory_csv.hpp"
#include "core/run/trajectory_rows.hpp"

namespace barsim {

class RunRecorder {
 public:
  /// Creates the directory if needed, truncates trajectory.csv and copies
  /// the scenario's file there as scenario.toml (unless it is that file). The scenario's timeline is
  /// the run's: it cuts the summary's phases and fills events.csv.
  RunRecorder(const Scenario& scenario, const std::filesystem::path& directory);

  /// Every step goes into the summary (its cable events too); every
  /// record_every-th into the CSV, with the impulses of the steps between.
  void add(const StepRecord& record);
  /// Incidents go into the summary and, by sim time, into events.csv.
  void add_incident(const RunIncident& incident);
  /// What the processes applied and refused: into the summary and events.csv.
  void add_applied(const AppliedEvent& e);
  void add_rejected(const RejectedSample& r);
  /// Which law flies vehicle index (0-based): the summary judges its integrator only under barsim's.
  void set_law(std::size_t index, VehicleLaw law) { summary_.set_law(index, law); }
  /// Pushes the CSV rows buffered so far to the file.
  void flush() { csv_.flush(); }
  RunSummary summary() const { return summary_.finish(); }
  std::int64_t rows() const { return csv_.rows(); }
  const std::filesystem::path& directory() const { return directory_; }

  /// Flushes the CSV, writes events.csv and summary.json (the summary with
  /// the given outcome, its incidents after those added, merged with extra
  /// keys). Returns the summary written. Rows the CSV could not write fail
  /// the outcome ("cannot write ...") unless it failed already; a completed
  /// run then throws that error once the directory is written.
  nlohmann::json finish(RunOutcome outcome, const nlohmann::json& extra);

 private:
  const Scenario* scenario_;
  std::filesystem::path directory_;
  TrajectoryCsvWriter csv_;
  TrajectoryRows rows_;
  fmt::memory_buffer line_;  ///< the row being written, reused
  RunSummaryBuilder summary_;
  std::vector<RunIncident> incidents_;
  std::vector<AppliedEvent> applied_;
  std::vector<RejectedSample> rejected_;
};

/// What events.csv holds besides the timeline.
struct EventLog {
  const std::vector<RunIncident>& incidents;
  const std::vector<AppliedEvent>& applied;
  const std::vector<RejectedSample>& rejected;
  const CableSummaryBuilder& cables;  ///< every step's slack and snap events
};

/// events.csv: one row per event, sorted by time. Columns: time, kind,
/// sequence, label, x, y, z, yaw_deg, pitch_deg, duration, target,
/// bar_offset, step, by, normal_force. A setpoint's x, y, z is its position
/// [m] (normal_force its F* [N]), a
/// disturbance's its force [N] (by: supervisor, step: where it takes effect);
/// an incident's kind is its own, its label its message, its target the
/// vehicle (by: plant); an `applied` row says who applied which event at
/// which step, a `rejected` row who refused what, and why (label); a
/// `slack` or `snap` row a cable event at its own time (label: what happened,
/// target: the cable's vehicle, step: the row whose step it happened in, by:
/// plant), the first kCableListLimit of them, and then one `cable_events` row
/// saying how many more there were.
void write_events_csv(const std::filesystem::path& path, const Scenario& scenario, const EventLog& log);
/// An incident as a row of events.csv, reported by `by` ("plant").
std::string incident_row(const RunIncident& incident, const std::string& by);

/// Writes a JSON document, replacing the file atomically (write then rename).
void write_json_file(const std::filesystem::path& path, const nlohmann::json& document);

}  // namespace barsim
