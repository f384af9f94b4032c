// When the lockstep plant may integrate from state k to k+1, without DDS
// (docs/runtime.md, "Time"): both vehicles' assigned agents
// answered state k, the supervisor's time grant covers k+1 with every
// disturbance it counts received, and the recorder is less than half its
// kept states behind. And, when it may not, why: the first condition that
// holds the run, in words a watchdog's error can carry.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "core/model/parameters.hpp"
#include "runtime/protocol/event_ledger.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::dds {

class LockstepGate {
 public:
  /// Per vehicle, the step its assigned agent's newest admitted command
  /// answers; nullopt when there is none (no command yet, unassigned, a
  /// rejoining agent that has not answered).
  using Answers = std::array<std::optional<std::int64_t>, kVehicles>;

  /// window: how far (in states) the plant may run ahead of the rows the
  /// recorder confirmed. The ledger must outlive the gate.
  LockstepGate(const EventLedger& disturbances, std::int64_t window);

  /// A recorder takes part (the run info says so).
  void set_recording(bool recording) { recording_ = recording; }
  void set_grant(const TimeGrant& grant) { grant_ = grant; }
  const std::optional<TimeGrant>& grant() const { return grant_; }
  void set_recorded(std::int64_t rows) { recorded_ = rows; }

  /// Every vehicle answered state k.
  static bool answered(std::int64_t k, const Answers& answers);
  /// The grant covers state k and every disturbance it counts is held.
  bool covered(std::int64_t k) const;
  /// The recorder is close enough behind for state k to be published.
  bool recording_allows(std::int64_t k) const;
  /// State k+1 may be integrated and published.
  bool open(std::int64_t k, const Answers& answers) const {
    return answered(k, answers) && covered(k + 1) && recording_allows(k + 1);
  }
  /// Why state k+1 has not come after `bound` seconds: the first thing missing.
  std::string stall_reason(std::int64_t k, const Answers& answers, double bound) const;

 private:
  const EventLedger* disturbances_;
  std::int64_t window_;
  bool recording_ = false;
  std::optional<TimeGrant> grant_;
  std::int64_t recorded_ = 0;
};

}  // namespace barsim::dds
