// Writes a run directory (DESIGN.md): trajectory.csv and summary.json, from
// step records. `barsim sim` feeds it from the in-process loop and the
// distributed recorder feeds it from the topics.
#pragma once

#include <filesystem>

#include "core/sim/run_summary.hpp"
#include "core/sim/trajectory_csv.hpp"

namespace barsim {

class RunRecorder {
 public:
  /// Creates the directory if needed and truncates trajectory.csv.
  RunRecorder(const Scenario& scenario, const std::filesystem::path& directory);

  /// Every step goes into the summary; every record_every-th into the CSV.
  void add(const StepRecord& record);
  RunSummary summary() const { return summary_.finish(); }
  std::int64_t rows() const { return csv_.rows(); }
  const std::filesystem::path& directory() const { return directory_; }

  /// Flushes the CSV and writes summary.json: the summary with the given
  /// status, merged with extra keys. Returns the summary written.
  nlohmann::json finish(const std::string& status, const nlohmann::json& extra);

 private:
  const Scenario* scenario_;
  std::filesystem::path directory_;
  TrajectoryCsvWriter csv_;
  RunSummaryBuilder summary_;
  std::int64_t last_step_;
};

/// Writes a JSON document, replacing the file atomically (write then rename).
void write_json_file(const std::filesystem::path& path, const nlohmann::json& document);

}  // namespace barsim
