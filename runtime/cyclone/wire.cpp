#include "runtime/cyclone/wire.hpp"

#include <stdexcept>

namespace barsim::dds::cyclone {

barsim_msg_StateBatch Codec<StateBatch>::encode(const StateBatch& batch) {
  if (batch.states.size() > StateBatch::kCapacity) {
    throw std::logic_error("a batch of more than TRAJECTORY_BATCH states");
  }
  buffer.clear();
  for (const PlantSample& s : batch.states) buffer.push_back(to_msg(s));
  barsim_msg_StateBatch m{};
  m.states._maximum = barsim_msg_TRAJECTORY_BATCH;
  m.states._length = static_cast<std::uint32_t>(buffer.size());
  m.states._buffer = buffer.data();
  m.states._release = false;
  return m;
}

void Codec<StateBatch>::decode(const barsim_msg_StateBatch& m, StateBatch& out) {
  out.states.clear();
  for (std::uint32_t k = 0; k < m.states._length; ++k) out.states.push_back(from_msg(m.states._buffer[k]));
}

}  // namespace barsim::dds::cyclone
