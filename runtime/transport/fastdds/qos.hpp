// Each delivery kind of topics.hpp as Fast DDS QoS: the same semantics as
// Cyclone's (runtime/transport/cyclone/qos.cpp, docs/topics.md), plus what Fast DDS
// needs said: no resource limit below keep-all, data sharing (shared
// memory) only where the configuration asks for it and the topic can have
// it, a heartbeat period short enough that waiting for acknowledgements
// takes milliseconds, not the default 3 s, and on writers the two settings
// that keep Fast DDS's event thread and the readers' answers out of each
// step (kNackSuppression, no piggybacked heartbeats on streams;
// docs/performance.md, "Fast DDS per step").
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "runtime/protocol/topics.hpp"

namespace barsim::dds::fastdds {

/// A writer's heartbeat period [s]: how soon it asks its readers to acknowledge.
inline constexpr double kHeartbeatPeriod = 0.05;

/// How long a writer ignores a reader's negative acknowledgement of a sample
/// it has just sent [s] (Fast DDS's nack suppression; its default, 0, wakes its
/// event thread for every sample to every reader). Well under the heartbeat
/// period, so that a reader's answer to a heartbeat is never ignored: a lost
/// sample is sent again after the next heartbeat as before.
inline constexpr double kNackSuppression = 0.005;
static_assert(kNackSuppression < kHeartbeatPeriod / 2);

/// The data sharing a configuration asks for (its data_writer or data_reader
/// profile "barsim", config/fastdds-shm.xml), and whether a topic's type is keyed.
struct TopicSharing {
  bool asked = false;
  eprosima::fastdds::dds::DataSharingQosPolicy policy;  ///< the profile's, when asked
  bool keyed = true;
};

/// liveliness_lease > 0: automatic liveliness with that lease (docs/runtime.md).
/// Data sharing as `sharing` asks on an unkeyed stream, off everywhere else.
/// A stream's writer sends its heartbeats on their period only, not on its
/// samples as well: a reader then answers every 50 ms, not at every sample.
eprosima::fastdds::dds::DataWriterQos writer_qos(Delivery delivery, double liveliness_lease,
                                                 const TopicSharing& sharing);
/// `newest_only` turns a stream reader into keep-last 1; data sharing as writer_qos.
eprosima::fastdds::dds::DataReaderQos reader_qos(Delivery delivery, bool newest_only, const TopicSharing& sharing);

}  // namespace barsim::dds::fastdds
