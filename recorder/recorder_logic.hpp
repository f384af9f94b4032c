// The recorder's part of a run without the middleware (docs/runtime.md, "The
// run directory" and "How a run ends"): row k of trajectory.csv is the
// plant's state k with the commands the plant held over step k (carried by
// state k+1, and for the last step by the epilogue), written in step order
// whatever order the batches come in, once each. Rows whose state the plant
// reported lost are noted missing and never wait; the plant's DONE ends the
// recording, completed only with every row in; the plant's own end (stopped,
// interrupted, failed, lost) is the run's outcome. RecorderNode wires it to
// dds::Node through RecorderTransport; tests/unit/recorder drives it with a fake.
#pragma once

#include <array>
#include <chrono>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/run/run_outcome.hpp"
#include "core/run/run_recorder.hpp"
#include "runtime/protocol/command_statistics.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/peers.hpp"
#include "runtime/protocol/recording_buffer.hpp"

namespace barsim::recorder {

/// What the recorder's logic needs of the middleware.
class RecorderTransport {
 public:
  virtual ~RecorderTransport() = default;
  /// Handles what is still in the readers: their samples reach RecorderLogic's on_* methods.
  virtual void drain() = 0;
  /// The plant's last status, nullptr before one came.
  virtual const dds::PeerStatus* plant() const = 0;
  /// The plant's loss once it stands: "the plant (4290@host) is gone: its liveliness lapsed".
  virtual std::optional<std::string> plant_lost() const = 0;
  /// Tells the plant that the rows before `rows` are recorded (barsim/recorded).
  virtual void confirm(std::int64_t rows) = 0;
};

/// What summary.json says of the run besides the recording.
struct RunFacts {
  std::string run_id;
  dds::ClockMode clock = dds::ClockMode::kLockstep;
  int domain = 0;
  std::uint32_t incarnation = 0;  ///< this recorder's
};

class RecorderLogic {
 public:
  /// The scenario and the transport must outlive the logic.
  RecorderLogic(const Scenario& scenario, RunFacts facts, RecorderTransport& transport);

  // What the transport's readers deliver.
  /// Throws std::runtime_error naming the state if a state's cable fields
  /// are out of range or non-finite (dds::cable_problem).
  void on_states(const dds::StateBatch& batch);
  void on_incident(const dds::Incident& m);
  void on_report(const dds::EventReport& m);
  void on_vehicle(const dds::VehicleDescription& m);
  /// barsim/progress: which recorder the plant records to.
  void on_progress(const dds::Progress& m) { plant_records_to_ = m.recorder; }
  /// Throws dds::PlaceTaken if the plant records to another recorder:
  /// discovery has no order, so this one's claim may have found the place
  /// free before it heard the recorder holding it (run_lobby.hpp). Before
  /// anything is written as the run's outcome.
  void check_the_place() const;

  /// Opens the run directory: the run's pace is measured from now on.
  void start(const std::filesystem::path& out);
  /// The outcome if the plant ended the run without its DONE (stopped,
  /// interrupted, failed, or gone): only the plant's end counts, since it
  /// reacts to every other process's failure.
  std::optional<RunOutcome> ended_early() const;
  /// The plant said DONE: it comes once this recorder confirmed every row,
  /// and after every incident and report of the run.
  bool plant_done() const;
  /// The plant is paused: the recorder's watchdog waits too.
  bool plant_held() const;
  /// After each pump: writes the rows that are ready, pushes them to the
  /// file, and tells the plant how far the recording is when that changed.
  void advance();
  /// Rows 0 .. progress()-1 are written or missing.
  std::int64_t progress() const { return next_; }
  /// The watchdog's message: "no new step for 4 s (have 12 of 101)".
  std::string stall(double bound) const;
  /// On the plant's DONE: writes the run directory, completed if every row
  /// is in, else failed by the recorder naming the rows it misses.
  RunOutcome complete();
  /// What ended the recorder otherwise (dds::drive's on_end): interrupted,
  /// stalled (its watchdog) or failed (anything else, by the recorder).
  void end(dds::Phase phase, const std::exception& why);
  /// Writes the run directory with this outcome: the rows still in the
  /// readers, those beyond a gap unless it completed, the incidents and
  /// reports. Once; nothing before start().
  void finish(const RunOutcome& outcome);
  std::int64_t rows() const { return recorder_ ? recorder_->rows() : 0; }
  /// The rows that will never be written, as summary.json's missing_rows lists them.
  const std::vector<dds::StepRange>& missing() const { return missing_; }

 private:
  /// Writes every row whose state and held commands have arrived, in order.
  void emit_ready_rows();
  /// Writes what arrived beyond a gap (the run ended without it), noting the rows in between as missing.
  void emit_rows_after_gaps();
  /// Writes row k from state k and the sample that closes it.
  void emit(const dds::PlantSample& state, const dds::PlantSample& next);
  /// This state will never come: the plant dropped it before this recorder confirmed it, and a later one came.
  bool state_lost(std::int64_t step) const;
  void note_missing(std::int64_t row);
  std::int64_t missing_rows() const;
  bool finished() const { return next_ > last_step_; }
  /// summary.json's keys of the recording: its pace, the commands' statistics, the rows missing.
  nlohmann::json recording_json() const;

  const Scenario* scenario_;
  RunFacts facts_;
  RecorderTransport* transport_;
  std::int64_t last_step_;
  std::optional<RunRecorder> recorder_;
  bool written_ = false;  ///< finish() wrote the run directory
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();  ///< reset by start()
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
  std::uint32_t plant_records_to_ = 0;       ///< the recorder the plant's progress names; 0: none yet
  std::int64_t next_ = 0;                    ///< rows 0 .. next_-1 are written or missing
  std::int64_t confirmed_ = -1;              ///< the rows last confirmed to the plant
  std::int64_t flushed_ = 0;                 ///< the rows last pushed to the file
  dds::CommandStatistics statistics_;
  /// From each vehicle's description (barsim/vehicle): unknown until one arrives.
  std::array<VehicleLaw, kVehicles> laws_{VehicleLaw::kUnknown, VehicleLaw::kUnknown};
};

}  // namespace barsim::recorder
