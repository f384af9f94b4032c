#include "runtime/process/trajectory_batcher.hpp"

namespace barsim::dds {

TrajectoryBatcher::TrajectoryBatcher(Participant& participant, std::size_t capacity, double max_age_seconds)
    : publication_(participant, kTrajectoryTopic),
      buffer_(StateBatch::kCapacity,
              std::chrono::duration_cast<Buffer::Clock::duration>(std::chrono::duration<double>(max_age_seconds)),
              capacity) {
  batch_.states.reserve(StateBatch::kCapacity);
}

bool TrajectoryBatcher::add(const PlantSample& state) { return buffer_.add(state, Buffer::Clock::now()); }

void TrajectoryBatcher::write(const Buffer::Batch& states) {
  batch_.states.assign(states.begin(), states.end());
  publication_.write(batch_);
}

}  // namespace barsim::dds
