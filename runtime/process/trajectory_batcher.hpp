// The plant's side of barsim/trajectory: a RecordingBuffer of its states and
// the writer of their batches. Batches are taken under the node's lock
// (take_unsent()) and written by the node's own thread with the lock released
// (write()), never from a listener, because a keep-all writer may block
// until the recorder catches up.
#pragma once

#include <vector>

#include "runtime/protocol/recording_buffer.hpp"
#include "runtime/transport/middleware.hpp"

namespace barsim::dds {

class TrajectoryBatcher {
 public:
  using Buffer = RecordingBuffer<PlantSample>;

  /// capacity: the states kept for a recorder that is away (recording_buffer.hpp).
  TrajectoryBatcher(Participant& participant, std::size_t capacity, double max_age_seconds = 0.1);
  /// Adds a state; returns true when this closed a batch (time to write).
  bool add(const PlantSample& state);
  Buffer& buffer() { return buffer_; }
  const Buffer& buffer() const { return buffer_; }
  void write(const Buffer::Batch& batch);
  Writer<StateBatch>& writer() { return publication_.writer(); }
  const Writer<StateBatch>& writer() const { return publication_.writer(); }

 private:
  Publication<StateBatch> publication_;
  Buffer buffer_;
  StateBatch batch_;  ///< write()'s, reused
};

}  // namespace barsim::dds
