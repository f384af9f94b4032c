// The topic list: names, partitions, and that the docs describe each topic.
#include "runtime/protocol/topics.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/control/saturation.hpp"

namespace barsim::dds {
namespace {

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
  const std::regex row(R"(^\| `(barsim/[a-z_0-9/]+)` \|)");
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

}  // namespace
}  // namespace barsim::dds
