// barsim-recorder --out DIR: a passive participant that writes the run
// directory (trajectory.csv, events.csv, summary.json, scenario.toml) from
// what the plant sends on barsim/trajectory: row k is the plant's state k
// with the commands the plant held over step k (carried by state k+1, and
// for the last step by the epilogue), so a lockstep run gives exactly the
// rows of `barsim sim`. It confirms the rows it holds on barsim/recorded,
// so that the plant keeps what it has not confirmed and can send it again.
#pragma once

#include <array>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>

#include "core/run/run_recorder.hpp"
#include "runtime/command_statistics.hpp"
#include "runtime/lifecycle.hpp"
#include "runtime/messages.hpp"
#include "runtime/node.hpp"
#include "runtime/recording_buffer.hpp"

namespace barsim::recorder {

class RecorderNode : private dds::Lifecycle {
 public:
  RecorderNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, std::filesystem::path out);
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override;
  void on_follow() override;
  std::string on_done() override;
  /// Writes the run directory with what ended the run, unless it is written.
  void on_end(dds::Phase phase, const std::exception& why) override;
  std::int64_t step() const override { return next_; }

  void on_states(const dds::StateBatch& batch);
  void on_report(const dds::EventReport& m);
  /// Writes every row whose state and held commands have arrived, in order.
  void emit_ready_rows();
  /// Tells the plant how far the recording is, when that changed.
  void confirm_rows();
  bool finished() const { return next_ > last_step_; }
  /// Writes what arrived beyond a gap (the run ended without it), noting the rows in between as missing.
  void emit_rows_after_gaps();
  /// This state will never come: the plant dropped it before this recorder confirmed it, and a later one came.
  bool state_lost(std::int64_t step) const;
  void note_missing(std::int64_t row);
  std::int64_t missing_rows() const;
  /// Writes the run directory's summary with this status (once).
  void finish(const std::string& status);
  /// The summary's status if another participant ended the run early.
  std::optional<std::string> why_the_run_ended() const;

  dds::NodeOptions options_;
  Scenario scenario_;
  std::int64_t last_step_;
  std::filesystem::path out_;
  dds::Node node_;
  const dds::Reader* trajectory_ = nullptr;
  dds::Publication<dds::Recorded> recorded_;
  std::optional<RunRecorder> recorder_;
  bool written_ = false;  ///< finish() wrote the run directory
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();  ///< reset once ready
  std::optional<std::chrono::steady_clock::time_point> first_state_at_;               ///< when the first states came
  std::optional<std::chrono::steady_clock::time_point> last_row_at_;                  ///< when the last row was in
  std::map<std::int64_t, dds::PlantSample> pending_states_;
  std::optional<dds::PlantSample> epilogue_;
  std::vector<RunIncident> incidents_;
  std::vector<AppliedEvent> applied_;
  std::vector<RejectedSample> rejected_;
  std::uint32_t rejected_commands_ = 0;
  std::vector<dds::StepRange> lost_states_;  ///< reported by the plant
  std::vector<dds::StepRange> missing_;      ///< rows that will never be written
  std::int64_t next_ = 0;                    ///< rows 0 .. next_-1 are written or missing
  std::int64_t confirmed_ = -1;              ///< the rows last confirmed to the plant
  dds::CommandStatistics statistics_;
  /// From each vehicle's description (barsim/vehicle): unknown until one arrives.
  std::array<VehicleLaw, kVehicles> laws_{VehicleLaw::kUnknown, VehicleLaw::kUnknown};
};

}  // namespace barsim::recorder
