#include "runtime/process/run_close.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <exception>

#include "runtime/protocol/watchdog.hpp"

namespace barsim::dds {

void stay_until_ended(Node& node, const PeerTable& peers, Role role, EndOf end, double timeout) noexcept {
  if (peers.find(role, 0) == nullptr) return;
  const auto ended = [&] { return peers.gone(role, 0) || (end == EndOf::kStatus && peers.finished(role, 0)); };
  try {
    Watchdog watchdog(timeout);
    while (!ended() && !node.shutdown_requested()) {
      if (watchdog.expired()) {
        fmt::print(stderr, "{}: warning: leaving before the {} ended ({} s)\n", node.name(), role_name(role, 0),
                   timeout);
        return;
      }
      node.pump(std::min(Node::kPollPeriod, watchdog.remaining()));
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: warning: stopped waiting for the {} to end: {}\n", node.name(), role_name(role, 0),
               e.what());
  }
}

namespace {

/// Why the judge's word is not that the run completed.
std::string not_completed(const PeerTable& peers, Role judge, double waited) {
  const std::string who = role_name(judge, 0);
  const PeerStatus* p = peers.find(judge, 0);
  if (const auto failure = peers.failure()) return *failure;
  if (const auto interruption = peers.interruption()) return *interruption;
  if (p == nullptr) return fmt::format("this process never heard from the {}", who);
  if (peers.gone(judge, 0)) {
    return fmt::format("the {} ({}) left without saying how the run ended{}", who, p->origin,
                       p->phase == Phase::kLost ? ": its liveliness lapsed" : "");
  }
  return fmt::format("the {} ({}) had not said how the run ended within {} s", who, p->origin, waited);
}

}  // namespace

void confirm_the_run_completed(Node& node) {
  const Role judge = node.run_info() && node.run_info()->recorder ? Role::kRecorder : Role::kPlant;
  const PeerTable& peers = node.peers();
  const double bound = 2.0 * node.liveliness_lease() + 1.0;
  if (node.role() == judge) {
    // Its own status is the run's outcome. It stays, as long as the others
    // may wait for that word, until they have left: one that lost it (a
    // freeze) and has not matched it again would otherwise see it leave
    // before its last word reached it (seen on Fast DDS: an agent exited 1
    // from a completed run).
    try {
      node.wait_until([&] { return !peers.anyone_present_but(node.role(), node.id()); }, bound,
                      [&] { return std::string("the others to leave"); });
    } catch (const WatchdogExpired&) {}
    return;
  }
  // A judge whose lease lapsed may be back in a moment (it was frozen, and
  // its last word comes when it is rediscovered): only its word ends the wait.
  try {
    node.wait_until([&] { return peers.finished(judge, 0) || peers.find(judge, 0) == nullptr; }, bound,
                    [&] { return std::string("no word from the judge"); });
  } catch (const WatchdogExpired&) {}
  if (peers.in_phase(judge, 0, {Phase::kDone})) return;
  throw RunIncomplete(fmt::format("{}: the run did not complete: {}", node.name(), not_completed(peers, judge, bound)));
}

namespace {

class NodeHost final : public LifecycleHost {
 public:
  NodeHost(Node& node, double timeout) : node_(node), timeout_(timeout) {}
  void publish_status(Phase phase, std::int64_t step, const std::string& message) override {
    node_.publish_status(phase, step, message);
    // Without it a peer can see the participant go before the status arrives
    // and take it for a death (seen on Fast DDS: a run interrupted by SIGINT
    // summarised as failed: "the plant is gone"). Not when every peer has
    // gone: a frozen process that resumes alone would wait for the dead.
    if (terminal(phase) && node_.peers().anyone_present()) node_.deliver_status();
  }
  void depart(Departure departure) noexcept override {
    switch (departure) {
      case Departure::kAtOnce:
        return;
      case Departure::kAfterTheSupervisor:
        return leave_after_the_supervisor(node_, node_.peers(), timeout_);
      case Departure::kAfterTheRecorder:
        return stay_until_ended(node_, node_.peers(), Role::kRecorder, EndOf::kStatus, timeout_);
    }
  }
  void confirm_the_run_completed() override { dds::confirm_the_run_completed(node_); }

 private:
  Node& node_;
  double timeout_;
};

}  // namespace

void drive(Node& node, Lifecycle& lifecycle, const Departures& departures, double timeout) {
  NodeHost host(node, timeout);
  drive(host, lifecycle, departures);
}

}  // namespace barsim::dds
