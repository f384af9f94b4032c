#include "runtime/peers.hpp"

#include <fmt/format.h>

namespace barsim::dds {

std::string role_name(int role, int id) {
  switch (role) {
    case barsim_msg_ROLE_PLANT: return "plant";
    case barsim_msg_ROLE_AGENT: return fmt::format("agent {}", id);
    case barsim_msg_ROLE_SUPERVISOR: return "supervisor";
    case barsim_msg_ROLE_RECORDER: return "recorder";
    case barsim_msg_ROLE_LAUNCHER: return "launcher";
  }
  return fmt::format("role {} id {}", role, id);
}

std::optional<std::pair<std::string, std::string>> PeerTable::update(const barsim_msg_Status& s,
                                                                     const dds_sample_info_t& info) {
  PeerStatus next{s.phase, s.step, s.incarnation, s.origin, s.message, info.publication_handle};
  PeerStatus& current = peers_[{s.role, s.id}];
  const bool live = current.writer != 0 && current.phase != barsim_msg_PHASE_DONE &&
                    current.phase != barsim_msg_PHASE_FAILED;
  if (live && current.writer != next.writer && current.origin != next.origin) {
    return std::pair{current.origin, next.origin};
  }
  current = std::move(next);
  return std::nullopt;
}

const PeerStatus* PeerTable::find(int role, int id) const {
  const auto it = peers_.find({role, id});
  return it == peers_.end() ? nullptr : &it->second;
}

bool PeerTable::in_phase(int role, int id, std::initializer_list<int> phases) const {
  const PeerStatus* p = find(role, id);
  if (p == nullptr) return false;
  for (int phase : phases) {
    if (p->phase == phase) return true;
  }
  return false;
}

std::optional<std::string> PeerTable::failure() const {
  for (const auto& [key, p] : peers_) {
    if (p.phase == barsim_msg_PHASE_FAILED) return fmt::format("{} failed: {}", role_name(key.first, key.second), p.message);
  }
  return std::nullopt;
}

}  // namespace barsim::dds
