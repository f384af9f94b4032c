// QoS of each delivery kind, read back from Cyclone's QoS objects, and the messages of check().
#include "runtime/transport/cyclone/qos.hpp"

#include <gtest/gtest.h>

#include <string>

namespace barsim::dds::cyclone {
namespace {

struct Read {
  dds_reliability_kind_t reliability;
  dds_durability_kind_t durability;
  dds_history_kind_t history;
  int32_t depth;
};

Read read(Delivery delivery, Endpoint endpoint, bool newest_only = false) {
  Qos q;
  apply_delivery(q, delivery, endpoint, newest_only);
  Read r{};
  dds_duration_t blocking;
  EXPECT_TRUE(dds_qget_reliability(q.get(), &r.reliability, &blocking));
  EXPECT_TRUE(dds_qget_durability(q.get(), &r.durability));
  EXPECT_TRUE(dds_qget_history(q.get(), &r.history, &r.depth));
  return r;
}

TEST(Topics, StreamWritersNeverBlockAndReadersKeepEverything) {
  const Read writer = read(Delivery::kStream, Endpoint::kWriter);
  EXPECT_EQ(writer.reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(writer.durability, DDS_DURABILITY_VOLATILE);
  EXPECT_EQ(writer.history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(writer.depth, kStreamDepth);
  EXPECT_EQ(read(Delivery::kStream, Endpoint::kReader).history, DDS_HISTORY_KEEP_ALL);
  const Read newest = read(Delivery::kStream, Endpoint::kReader, true);
  EXPECT_EQ(newest.history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(newest.depth, 1);
}

TEST(Topics, RecordingIsLosslessOnBothSides) {
  for (Endpoint e : {Endpoint::kReader, Endpoint::kWriter}) {
    const Read r = read(Delivery::kRecording, e);
    EXPECT_EQ(r.reliability, DDS_RELIABILITY_RELIABLE);
    EXPECT_EQ(r.history, DDS_HISTORY_KEEP_ALL);
  }
}

TEST(Topics, EventsAndLatestValuesReachLateJoiners) {
  EXPECT_EQ(read(Delivery::kEvents, Endpoint::kReader).durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  EXPECT_EQ(read(Delivery::kEvents, Endpoint::kWriter).history, DDS_HISTORY_KEEP_ALL);
  const Read latest = read(Delivery::kLatest, Endpoint::kWriter);
  EXPECT_EQ(latest.durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  EXPECT_EQ(latest.history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(latest.depth, 1);
}

TEST(Check, NamesTheCallTheTopicAndCycloneReason) {
  EXPECT_EQ(check(3, "take", "barsim/state"), 3);
  try {
    check(DDS_RETCODE_TIMEOUT, "write", "barsim/trajectory");
    FAIL() << "a negative return code must throw";
  } catch (const DdsError& e) {
    EXPECT_EQ(std::string(e.what()), std::string("write barsim/trajectory: ") + dds_strretcode(DDS_RETCODE_TIMEOUT));
  }
}

}  // namespace
}  // namespace barsim::dds::cyclone
