// The rows of trajectory.csv, decimated, with the impulses of skipped steps
// carried into the next row: no equation.

#include "core/run/trajectory_rows.hpp"

#include "core/run/trajectory_csv.hpp"

namespace barsim {

TrajectoryRows::TrajectoryRows(const Scenario& scenario)
    : last_step_(scenario.simulation.steps()),
      record_every_(scenario.simulation.record_every),
      measured_(scenario.simulation.sensed()) {}

std::string TrajectoryRows::header() const { return TrajectoryCsvWriter::header(measured_); }

bool TrajectoryRows::append(const StepRecord& record, fmt::memory_buffer& out) {
  const std::array<double, kVehicles>& impulse = record.cables.impulse;
  if (!is_recorded_step(record.step, last_step_, record_every_)) {
    // A step without a row: its impulses go into the next row's.
    for (size_t j = 0; j < kVehicles; ++j)
      carried_impulse_[j] = carrying_ ? carried_impulse_[j] + impulse[j] : impulse[j];
    carrying_ = true;
    return false;
  }
  if (carrying_) {
    std::array<double, kVehicles> since_last_row{};
    for (size_t j = 0; j < kVehicles; ++j) since_last_row[j] = carried_impulse_[j] + impulse[j];
    TrajectoryCsvWriter::append_row(out, record, since_last_row, measured_);
    carrying_ = false;
  } else {
    TrajectoryCsvWriter::append_row(out, record, measured_);  // its own impulses, bit for bit
  }
  return true;
}

}  // namespace barsim
