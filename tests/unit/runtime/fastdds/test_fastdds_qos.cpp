// The Fast DDS writer settings that keep its event thread and the readers'
// answers out of each lockstep step (runtime/transport/fastdds/qos.hpp), and
// that a lost sample is still repaired at the next heartbeat.
#include "runtime/transport/fastdds/qos.hpp"

#include <gtest/gtest.h>

#include "runtime/transport/fastdds/entities.hpp"

namespace barsim::dds::fastdds {
namespace {

double seconds(const eprosima::fastrtps::Duration_t& d) { return d.seconds + d.nanosec * 1e-9; }

constexpr Delivery kDeliveries[] = {Delivery::kStream, Delivery::kRecording, Delivery::kEvents, Delivery::kLatest};

TEST(FastddsWriterQos, EveryWriterSuppressesNacksForLessThanHalfAHeartbeatPeriod) {
  for (const Delivery delivery : kDeliveries) {
    const auto qos = writer_qos(delivery, 1.0, TopicSharing{});
    const auto& times = qos.reliable_writer_qos().times;
    EXPECT_NEAR(seconds(times.nackSupressionDuration), kNackSuppression, 1e-9);
    EXPECT_NEAR(seconds(times.heartbeatPeriod), kHeartbeatPeriod, 1e-9);
    EXPECT_LT(2 * seconds(times.nackSupressionDuration), seconds(times.heartbeatPeriod));
  }
}

TEST(FastddsWriterQos, OnlyStreamWritersLeaveTheirHeartbeatsOffTheirSamples) {
  for (const Delivery delivery : kDeliveries) {
    const auto qos = writer_qos(delivery, 1.0, TopicSharing{});
    EXPECT_EQ(qos.reliable_writer_qos().disable_heartbeat_piggyback, delivery == Delivery::kStream);
    EXPECT_EQ(qos.reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  }
}

}  // namespace
}  // namespace barsim::dds::fastdds
