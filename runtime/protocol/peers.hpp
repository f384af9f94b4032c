// What a process knows of the others from the status topic: who is there, in
// which phase, from which process, and which are gone.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/watchdog.hpp"

namespace barsim::dds {

/// How a process that ends because of another one says so in its status
/// ("plant: stopping because the agent 1 was interrupted").
inline constexpr std::string_view kStoppingBecause = "stopping because";

using PeerClock = std::chrono::steady_clock;

struct PeerStatus {
  Phase phase = Phase::kStarting;
  std::int64_t step = 0;
  std::uint32_t incarnation = 0;
  std::string origin;
  std::string message;
  bool gone = false;                ///< its status instance went not-alive: the process left (or died)
  PeerClock::time_point lost_at{};  ///< when this process noticed (gone)
};

/// When a loss noticed at some time stands, and what to add to its message.
/// A process that was itself frozen sees every peer's lease lapse although
/// the peers are alive: such a loss stands only if the peer does not come
/// back in time (runtime/process/node.cpp).
struct LossReview {
  PeerClock::time_point stands_from;
  std::string note;  ///< appended to "its liveliness lapsed"
  /// This process's own freeze explains the lapse: the peer may be alive,
  /// even one that had finished (it may be waiting for this process's word).
  bool after_own_freeze = false;
};
using LossRule = std::function<LossReview(PeerClock::time_point lost_at)>;

class PeerTable {
 public:
  /// rule decides when a loss stands (default: at once); clock is the time source (tests).
  explicit PeerTable(LossRule rule = {}, std::function<PeerClock::time_point()> clock = &PeerClock::now);
  /// Records a status sample, or an instance state change (a process gone:
  /// Phase::kLost unless it had finished). While a process holds a role and
  /// id, samples from another process claiming them are ignored; a new
  /// sample from a process that was lost brings it back.
  void update(const StatusMessage& status, const SampleInfo& info);
  /// Whether (role, id) finished (done, failed, stopped, interrupted).
  bool finished(Role role, int id) const;
  /// Whether the process followed for (role, id) has left: deleted its
  /// participant after finishing, or died (its lease lapsed and the loss
  /// stands: a lapse seen after this process was frozen may be undone).
  bool gone(Role role, int id) const;
  /// Whether any process followed has not left (in gone()'s sense).
  bool anyone_present() const;
  /// Whether a process other than (role, id) is present.
  bool anyone_present_but(Role role, int id) const;
  const PeerStatus* find(Role role, int id) const;
  /// Whether (role, id) reported one of the phases.
  bool in_phase(Role role, int id, std::initializer_list<Phase> phases) const;
  /// The plant is paused, waiting for a lost vehicle's agent or the recorder
  /// (progress watchdogs wait too: the plant's own rejoin timeout bounds the pause).
  bool plant_paused() const { return in_phase(Role::kPlant, 0, {Phase::kPaused}); }
  /// The first peer that failed or stopped the run, as "name failed: message".
  std::optional<std::string> failure() const;
  /// The peer a signal stopped, as "the agent 2 was interrupted" (else the
  /// first that stopped because of another's interruption).
  std::optional<std::string> interruption() const;
  /// Throws Interrupted if a peer was interrupted, else std::runtime_error if
  /// one failed or stopped the run; who ("plant") starts the message.
  void throw_if_ended(const std::string& who) const;
  /// The first peer among roles whose loss stands, as "the plant (4290@host)
  /// is gone: its liveliness lapsed".
  std::optional<std::string> lost(std::initializer_list<Role> roles) const;
  /// Whether (role, id) was lost, whether or not the loss stands yet.
  bool lapsed(Role role, int id) const;

 private:
  LossReview review(const PeerStatus& p) const;
  /// Whether p's loss stands by now (the rule's time has come).
  bool stands(const PeerStatus& p) const;
  /// Whether p has left: gone after finishing (a lapse this process's freeze
  /// explains is not that), or gone and its loss stands.
  bool left(const PeerStatus& p) const;

  std::map<std::pair<Role, int>, PeerStatus> peers_;
  LossRule rule_;
  std::function<PeerClock::time_point()> clock_;
};

/// "plant", "agent 2", "supervisor", "recorder".
std::string role_name(Role role, int id);

}  // namespace barsim::dds
