#include "runtime/run_close.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <exception>

#include "runtime/watchdog.hpp"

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

class NodeHost final : public LifecycleHost {
 public:
  NodeHost(Node& node, double timeout) : node_(node), timeout_(timeout) {}
  void publish_status(Phase phase, std::int64_t step, const std::string& message) override {
    node_.publish_status(phase, step, message);
    // Without it a peer can see the participant go before the status arrives
    // and take it for a death (seen on Fast DDS: a run interrupted by SIGINT
    // summarised as "failed: the plant is gone"). Not when every peer has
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
