// QoS of each delivery kind, read back from Cyclone's QoS objects, and the messages of check().
#include "runtime/topics.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/control/saturation.hpp"
#include "runtime/watchdog.hpp"

namespace barsim::dds {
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

std::string loopback_config() {
  std::ifstream in(BARSIM_LOOPBACK_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Topics, AReaderCreatedLateGetsEveryEventIssuedBefore) {
  // On the wire, not only in the QoS object: a restarted agent must get
  // setpoint 1 as well as setpoint 2 (Cyclone keeps only the last sample for
  // late joiners unless the durability-service history says otherwise).
  Participant participant(211, loopback_config());
  const Partition run(participant, run_partition("late-joiner"));
  const Partitions partitions{nullptr, &run};
  Publication<barsim_msg_Setpoint> setpoints(partitions, kSetpointTopic);
  for (std::uint32_t k = 1; k <= 3; ++k) {
    barsim_msg_Setpoint m{};
    m.sequence_number = k;
    m.label = const_cast<char*>("");
    setpoints.write(m);
  }
  Subscription<barsim_msg_Setpoint> late(partitions, kSetpointTopic);
  std::vector<std::uint32_t> received;
  Watchdog watchdog(10.0);
  while (received.size() < 3 && !watchdog.expired()) {
    late.reader().take_each(
        [&](const barsim_msg_Setpoint& m, const dds_sample_info_t&) { received.push_back(m.sequence_number); });
    dds_sleepfor(DDS_MSECS(10));
  }
  EXPECT_EQ(received, (std::vector<std::uint32_t>{1, 2, 3}));
}

TEST(Topics, TwoRunsOnOneDomainDoNotSeeEachOthersSamples) {
  // Each run's topics are in its own partition: a reader of run B never
  // matches run A's writer, though both are on one domain and one participant.
  Participant participant(212, loopback_config());
  const Partition a(participant, run_partition("run-a")), b(participant, run_partition("run-b"));
  Publication<barsim_msg_Progress> progress_a(Partitions{nullptr, &a}, kProgressTopic);
  Subscription<barsim_msg_Progress> reader_a(Partitions{nullptr, &a}, kProgressTopic);
  Subscription<barsim_msg_Progress> reader_b(Partitions{nullptr, &b}, kProgressTopic);
  progress_a.write(barsim_msg_Progress{7, 0.07});
  std::vector<std::int64_t> seen_a, seen_b;
  Watchdog watchdog(10.0);
  while (seen_a.empty() && !watchdog.expired()) {
    reader_a.reader().take_each(
        [&](const barsim_msg_Progress& m, const dds_sample_info_t&) { seen_a.push_back(m.step); });
    dds_sleepfor(DDS_MSECS(10));
  }
  reader_b.reader().take_each(
      [&](const barsim_msg_Progress& m, const dds_sample_info_t&) { seen_b.push_back(m.step); });
  EXPECT_EQ(seen_a, (std::vector<std::int64_t>{7}));
  EXPECT_TRUE(seen_b.empty());
  EXPECT_EQ(progress_a.writer().matched(), 1);
  EXPECT_EQ(reader_b.reader().matched(), 0);
}

TEST(Topics, OnlyTheRunAnnouncementIsInTheLobby) {
  for (const TopicInfo& t : kTopics) EXPECT_EQ(t.scope == Scope::kLobby, t.name == "barsim/run") << t.name;
  EXPECT_EQ(run_partition("8f2c1a9e0b3d"), "barsim.run.8f2c1a9e0b3d");
}

TEST(Topics, NamesAreUnderBarsimAndUnique) {
  std::set<std::string_view> names;
  for (const TopicInfo& t : kTopics) {
    EXPECT_EQ(t.name.substr(0, 7), "barsim/") << t.name;
    EXPECT_TRUE(names.insert(t.name).second) << t.name << " twice";
  }
}

TEST(Topics, DocsListEveryTopicAndNoOther) {
  // docs/topics.md's table has a row "| `barsim/...` | ..." per topic.
  std::ifstream in(BARSIM_SOURCE_DIR "/docs/topics.md");
  ASSERT_TRUE(in);
  std::set<std::string> documented;
  const std::regex row(R"(^\| `(barsim/[a-z_]+)` \|)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) documented.insert(m[1]);
  }
  std::set<std::string> topics;
  for (const TopicInfo& t : kTopics) topics.emplace(t.name);
  EXPECT_EQ(documented, topics);
}

/// A document's text with every run of white space made one space.
std::string words_of(const char* path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return std::regex_replace(text.str(), std::regex(R"(\s+)"), " ");
}

TEST(Topics, DocsGiveTheSaturationBitsInTheCodesOrder) {
  std::string numbered, listed;
  for (size_t b = 0; b < kSaturationChannels.size(); ++b) {
    numbered += fmt::format("{}{} {}", b == 0 ? "" : ", ", kSaturationChannels[b].key, b);
    listed += fmt::format("{}{}", b == 0 ? "" : ", ", kSaturationChannels[b].key);
  }
  EXPECT_NE(words_of(BARSIM_SOURCE_DIR "/docs/topics.md").find(numbered), std::string::npos) << numbered;
  EXPECT_NE(words_of(BARSIM_SOURCE_DIR "/docs/bridge.md").find(listed), std::string::npos) << listed;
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
}  // namespace barsim::dds
