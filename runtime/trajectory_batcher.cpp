#include "runtime/trajectory_batcher.hpp"

#include <utility>

namespace barsim::dds {

TrajectoryBatcher::TrajectoryBatcher(const Participant& participant, double max_age_seconds)
    : publication_(participant, kTrajectoryTopic),
      max_age_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(max_age_seconds))) {
  open_.reserve(barsim_msg_TRAJECTORY_BATCH);
}

bool TrajectoryBatcher::add(const barsim_msg_SystemState& state) {
  const auto now = std::chrono::steady_clock::now();
  if (open_.empty()) oldest_ = now;
  open_.push_back(state);
  if (open_.size() < barsim_msg_TRAJECTORY_BATCH && now - oldest_ < max_age_) return false;
  close();
  return true;
}

void TrajectoryBatcher::close() {
  if (open_.empty()) return;
  closed_.push_back(std::move(open_));
  open_.clear();
  open_.reserve(barsim_msg_TRAJECTORY_BATCH);
}

std::deque<std::vector<barsim_msg_SystemState>> TrajectoryBatcher::take_closed() { return std::exchange(closed_, {}); }

void TrajectoryBatcher::write(const std::vector<barsim_msg_SystemState>& states) {
  barsim_msg_StateBatch batch{};
  batch.states._maximum = barsim_msg_TRAJECTORY_BATCH;
  batch.states._length = static_cast<std::uint32_t>(states.size());
  batch.states._buffer = const_cast<barsim_msg_SystemState*>(states.data());
  batch.states._release = false;
  publication_.write(batch);
}

}  // namespace barsim::dds
