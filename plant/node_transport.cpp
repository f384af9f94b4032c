#include "plant/node_transport.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

namespace barsim::plant {

NodeTransport::NodeTransport(dds::Node& node, std::size_t recording_buffer)
    : node_(node),
      states_(node.participant(), dds::kStateTopic),
      trajectory_(node.participant(), recording_buffer),
      progress_(node.participant(), dds::kProgressTopic),
      assignments_(node.participant(), dds::kAssignmentTopic),
      incidents_(node.participant(), dds::kIncidentTopic),
      reports_(node) {}

void NodeTransport::log(const std::string& line) { fmt::print(stderr, "plant: {}\n", line); }

bool NodeTransport::agents_matched() const {
  return states_.writer().matched() >= 2 &&
         std::all_of(commands_.begin(), commands_.end(), [](const dds::Reader* r) { return r->matched() >= 1; });
}

void NodeTransport::write_trajectory() {
  if (!trajectory_.buffer().has_unsent()) return;
  const auto batches = trajectory_.buffer().take_unsent();
  node_.unlocked([&] {
    for (const auto& batch : batches) trajectory_.write(*batch);
    return true;
  });
}

void NodeTransport::wait_for_acknowledgements(bool states, double timeout) {
  node_.unlocked([&] {
    return (!states || states_.writer().wait_for_acks(timeout)) && trajectory_.writer().wait_for_acks(timeout);
  });
}

void NodeTransport::deliver_events(double timeout) {
  reports_.deliver(timeout);
  node_.unlocked([&] { return incidents_.writer().wait_for_acks(timeout); });
}

}  // namespace barsim::plant
