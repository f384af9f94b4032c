// The plant's side of barsim/trajectory: states collected into batches. A
// batch is closed when full, when older than a bound (so a slow or realtime
// run still streams) or on close(); closed batches are written by the node's
// own thread with write_closed(), never from a listener, because a keep-all
// writer may block until the recorder catches up.
#pragma once

#include <array>
#include <chrono>
#include <deque>
#include <vector>

#include "runtime/topics.hpp"

namespace barsim::dds {

class TrajectoryBatcher {
 public:
  explicit TrajectoryBatcher(const Participant& participant, double max_age_seconds = 0.1);
  /// Adds a state; returns true when this closed a batch (time to call write_closed()).
  bool add(const barsim_msg_SystemState& state);
  /// Closes the current batch, if it holds anything.
  void close();
  bool has_closed() const { return !closed_.empty(); }
  /// Takes the closed batches, to be written with write() outside the node's lock.
  std::deque<std::vector<barsim_msg_SystemState>> take_closed();
  void write(const std::vector<barsim_msg_SystemState>& batch);
  Writer<barsim_msg_StateBatch>& writer() { return publication_.writer(); }

 private:
  Publication<barsim_msg_StateBatch> publication_;
  std::vector<barsim_msg_SystemState> open_;
  std::deque<std::vector<barsim_msg_SystemState>> closed_;
  std::chrono::steady_clock::duration max_age_;
  std::chrono::steady_clock::time_point oldest_{};
};

}  // namespace barsim::dds
