#include "runtime/trajectory_batcher.hpp"

namespace barsim::dds {

TrajectoryBatcher::TrajectoryBatcher(const Partitions& partitions, std::size_t capacity, double max_age_seconds)
    : publication_(partitions, kTrajectoryTopic),
      buffer_(barsim_msg_TRAJECTORY_BATCH,
              std::chrono::duration_cast<Buffer::Clock::duration>(std::chrono::duration<double>(max_age_seconds)),
              capacity) {}

bool TrajectoryBatcher::add(const barsim_msg_SystemState& state) { return buffer_.add(state, Buffer::Clock::now()); }

void TrajectoryBatcher::write(const Buffer::Batch& states) {
  barsim_msg_StateBatch batch{};
  batch.states._maximum = barsim_msg_TRAJECTORY_BATCH;
  batch.states._length = static_cast<std::uint32_t>(states.size());
  batch.states._buffer = const_cast<barsim_msg_SystemState*>(states.data());
  batch.states._release = false;
  publication_.write(batch);
}

}  // namespace barsim::dds
