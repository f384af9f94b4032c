// Writes a run directory (DESIGN.md): trajectory.csv and summary.json, from
// step records. `barsim sim` feeds it from the in-process loop and the
// distributed recorder feeds it from the topics.
#pragma once

#include <filesystem>
#include <vector>

#include "core/sim/run_summary.hpp"
#include "core/sim/trajectory_csv.hpp"

namespace barsim {

class RunRecorder {
 public:
  /// Creates the directory if needed and truncates trajectory.csv.
  RunRecorder(const Scenario& scenario, const std::filesystem::path& directory);

  /// Every step goes into the summary; every record_every-th into the CSV.
  void add(const StepRecord& record);
  /// Events go into the summary's phases and into events.csv.
  void add_event(const SetpointEvent& e);
  void add_event(const DisturbanceEvent& e);
  /// Incidents go into the summary and, by sim time, into events.csv.
  void add_incident(const RunIncident& incident);
  /// Pushes the CSV rows buffered so far to the file.
  void flush() { csv_.flush(); }
  RunSummary summary() const { return summary_.finish(); }
  std::int64_t rows() const { return csv_.rows(); }
  const std::filesystem::path& directory() const { return directory_; }

  /// Flushes the CSV, writes events.csv and summary.json (the summary with
  /// the given status, merged with extra keys). Returns the summary written.
  nlohmann::json finish(const std::string& status, const nlohmann::json& extra);

 private:
  const Scenario* scenario_;
  std::filesystem::path directory_;
  TrajectoryCsvWriter csv_;
  RunSummaryBuilder summary_;
  std::int64_t last_step_;
  std::vector<SetpointEvent> setpoints_;
  std::vector<DisturbanceEvent> disturbances_;
  std::vector<RunIncident> incidents_;
};

/// events.csv: one row per event (time, kind, sequence, label, x, y, z,
/// yaw_deg, pitch_deg, duration, target, bar_offset; a setpoint's x, y, z is
/// its position [m], a disturbance's its force [N]; an incident's kind is
/// its own, its label its message, its target the vehicle), sorted by time.
void write_events_csv(const std::filesystem::path& path, const std::vector<SetpointEvent>& setpoints,
                      const std::vector<DisturbanceEvent>& disturbances, const std::vector<RunIncident>& incidents);

/// Writes a JSON document, replacing the file atomically (write then rename).
void write_json_file(const std::filesystem::path& path, const nlohmann::json& document);

}  // namespace barsim
