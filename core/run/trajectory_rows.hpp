// The rows of trajectory.csv from a run's step records (docs/runtime.md):
// every record_every-th step and the last one, a row after skipped steps
// carrying their cable impulses. RunRecorder writes these rows to the file
// and a campaign hashes them (core/study/campaign_sample.hpp), so both see the
// very same bytes. No equation.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <string>

#include "core/run/step_record.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim {

class TrajectoryRows {
 public:
  /// The scenario's decimation (record_every), last step and measured columns.
  explicit TrajectoryRows(const Scenario& scenario);

  /// The header line, with its newline.
  std::string header() const;
  /// Appends the step's row (with its newline) to `out` and returns true
  /// when the step has one; otherwise keeps its impulses for the next row
  /// and returns false. Steps come in order.
  bool append(const StepRecord& record, fmt::memory_buffer& out);

 private:
  std::int64_t last_step_;
  int record_every_;
  bool measured_;
  /// The impulses of the steps since the last row [N s], while carrying_.
  std::array<double, kVehicles> carried_impulse_{};
  bool carrying_ = false;
};

}  // namespace barsim
