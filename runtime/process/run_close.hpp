// How a process that has done its part leaves a run: the supervisor first.
#pragma once

#include "runtime/process/node.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/peers.hpp"

namespace barsim::dds {

enum class EndOf {
  kStatus,   ///< the process reported a final status (or died)
  kProcess,  ///< the process left: deleted its participant, or died
};

/// Returns when the process in `role` (id 0) has ended as `end` says; at
/// once if it was never seen; when a signal arrives; or after `timeout`
/// seconds, with a warning. Never throws.
///
/// The plant, the agents and the recorder wait for the supervisor's process
/// to leave once they have reported their own final status (done, failed,
/// stopped; not when a signal stopped them), and the supervisor, when the
/// run fails, for the recorder's final status. So the supervisor is the
/// first process of a run to exit, with the run directory already written,
/// and a container orchestrator that ends the whole project on the first
/// exit (`docker-compose up --exit-code-from supervisor`) takes the run's
/// status from it with every file in place.
void stay_until_ended(Node& node, const PeerTable& peers, Role role, EndOf end, double timeout) noexcept;

/// What the plant, the agents and the recorder do last: wait for the
/// supervisor's process to leave (bounded by their --startup-timeout).
inline void leave_after_the_supervisor(Node& node, const PeerTable& peers, double timeout) noexcept {
  stay_until_ended(node, peers, Role::kSupervisor, EndOf::kProcess, timeout);
}

/// Returns if the run completed, else throws RunIncomplete saying why: a
/// run with a recorder completed when the recorder, which writes its
/// summary, ended DONE; one without, when the plant did. Waits up to two
/// leases and a second for that word (it follows the plant's last word by
/// a moment, or comes when a judge that was frozen is rediscovered); the
/// judge itself stays as long, until the others have left, so that none
/// misses its word.
void confirm_the_run_completed(Node& node);

/// drive() for a node: the node publishes the statuses, each departure
/// waits at most `timeout` seconds (the node's --startup-timeout), and a
/// process that was DONE exits as the run ended (confirm_the_run_completed).
void drive(Node& node, Lifecycle& lifecycle, const Departures& departures, double timeout);

}  // namespace barsim::dds
