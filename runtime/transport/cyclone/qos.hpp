// Each delivery kind of topics.hpp as Cyclone QoS (docs/topics.md).
#pragma once

#include "runtime/protocol/topics.hpp"
#include "runtime/transport/cyclone/entities.hpp"

namespace barsim::dds::cyclone {

enum class Endpoint { kReader, kWriter };

/// Fills qos for a delivery kind and endpoint. `newest_only` turns a stream
/// reader into keep-last 1 (a realtime agent wants the newest state, not a backlog).
void apply_delivery(Qos& qos, Delivery delivery, Endpoint endpoint, bool newest_only = false);

}  // namespace barsim::dds::cyclone
