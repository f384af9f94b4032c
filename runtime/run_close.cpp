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

}  // namespace barsim::dds
