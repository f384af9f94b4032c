// Each delivery kind of topics.hpp as Fast DDS QoS: the same semantics as
// Cyclone's (runtime/transport/cyclone/qos.cpp, docs/topics.md), plus what Fast DDS
// needs said: no resource limit below keep-all, no data sharing (shared
// memory), and a heartbeat period short enough that waiting for
// acknowledgements takes milliseconds, not the default 3 s.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "runtime/protocol/topics.hpp"

namespace barsim::dds::fastdds {

/// A writer's heartbeat period [s]: how soon it asks its readers to acknowledge.
inline constexpr double kHeartbeatPeriod = 0.05;

/// liveliness_lease > 0: automatic liveliness with that lease (docs/runtime.md).
eprosima::fastdds::dds::DataWriterQos writer_qos(Delivery delivery, double liveliness_lease);
/// `newest_only` turns a stream reader into keep-last 1.
eprosima::fastdds::dds::DataReaderQos reader_qos(Delivery delivery, bool newest_only);

}  // namespace barsim::dds::fastdds
