// trajectory.csv of the run directory: a header row, then one row per
// recorded step with t, the 32 states of paper eq. 1, the tensions, each
// vehicle's u and thrust, the constraint residual, saturation flags, the
// step index, then each cable's mode (taut 1, slack 0) and the impulse it
// delivered since the row before (a decimated row sums the steps between);
// with `measured`, each vehicle's measurement its command was computed from
// (meas1_px .. meas1_wz, then meas2_*). Numbers are printed in the shortest form
// that reads back to the same double, so equal runs give equal bytes.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "core/run/step_record.hpp"

namespace barsim {

class TrajectoryCsvWriter {
 public:
  /// Creates (truncates) the file and writes the header; `measured` adds
  /// the measured columns (a scenario with sensing). Throws
  /// std::runtime_error on I/O failure.
  explicit TrajectoryCsvWriter(const std::filesystem::path& path, bool measured = false);
  ~TrajectoryCsvWriter();
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;

  /// A row with the record's own impulses (the step that ended at its time).
  void write(const StepRecord& record);
  /// A row whose impulse columns are `impulse` [N s]: those of the steps
  /// since the last row written, when rows are decimated (record_every).
  void write(const StepRecord& record, const std::array<double, kVehicles>& impulse);
  /// A row made elsewhere (TrajectoryRows), with its newline.
  void write_row(std::string_view line);
  /// Pushes buffered rows to the file. Rows are buffered up to 1 MiB (about
  /// 1,100 rows) and also reach the file when the buffer fills or the writer
  /// closes; a process killed outright loses at most that much. Throws
  /// std::runtime_error naming the file if rows could not be written.
  void flush();
  std::int64_t rows() const { return rows_; }

  static std::string header(bool measured = false);
  static std::string row(const StepRecord& record, bool measured = false);
  /// Appends record's row (with its newline) to out.
  static void append_row(fmt::memory_buffer& out, const StepRecord& record, bool measured = false);
  static void append_row(fmt::memory_buffer& out, const StepRecord& record,
                         const std::array<double, kVehicles>& impulse, bool measured = false);

 private:
  std::unique_ptr<char[]> file_buffer_;  ///< stdio's buffer for file_ (glibc ignores setvbuf's size without one)
  std::FILE* file_;
  fmt::memory_buffer line_;  ///< the row being written, reused
  std::filesystem::path path_;
  bool measured_;
  std::int64_t rows_ = 0;
};

/// Whether step k goes into trajectory.csv: every record_every-th step and the last one.
bool is_recorded_step(std::int64_t k, std::int64_t last, int record_every);

}  // namespace barsim
