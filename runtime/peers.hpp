// What a process knows of the others from the status topic: who is there, in
// which phase, from which process, and whether two processes claim one role.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "idl/barsim.h"
#include "runtime/cyclone.hpp"

namespace barsim::dds {

struct PeerStatus {
  int phase = barsim_msg_PHASE_STARTING;
  std::int64_t step = 0;
  std::uint32_t incarnation = 0;
  std::string origin;
  std::string message;
  dds_instance_handle_t writer = 0;
};

class PeerTable {
 public:
  /// Records a status sample. Returns the origins of two live processes
  /// claiming the same role and id, if this sample reveals such a pair.
  std::optional<std::pair<std::string, std::string>> update(const barsim_msg_Status& status,
                                                            const dds_sample_info_t& info);
  const PeerStatus* find(int role, int id) const;
  /// Whether (role, id) reported one of the phases.
  bool in_phase(int role, int id, std::initializer_list<int> phases) const;
  /// The first peer that reported PHASE_FAILED, as "name: message".
  std::optional<std::string> failure() const;

 private:
  std::map<std::pair<int, int>, PeerStatus> peers_;
};

/// "plant", "agent 2", "supervisor", "recorder".
std::string role_name(int role, int id);

}  // namespace barsim::dds
