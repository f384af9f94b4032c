// runtime/security: the roles' topics against the topic list, and where a
// role's files are. (The documents themselves and the checks of expired,
// foreign and tampered files run for real in tests/integration/test_security.py.)
#include "runtime/transport/security.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "runtime/process/main_support.hpp"
#include "runtime/protocol/topics.hpp"

namespace barsim::dds {
namespace {

using ::testing::HasSubstr;

bool lists(const std::vector<std::string_view>& topics, std::string_view name) {
  return std::find(topics.begin(), topics.end(), name) != topics.end();
}

const RoleTopics& of(std::string_view role) {
  const auto& t = role_topics();
  return *std::find_if(t.begin(), t.end(), [&](const RoleTopics& r) { return r.role == role; });
}

TEST(Security, EveryTopicHasAPublisherAndASubscriberAndEveryRoleItsOwnList) {
  ASSERT_EQ(role_topics().size(), kSecurityRoles.size());
  for (size_t k = 0; k < kSecurityRoles.size(); ++k) EXPECT_EQ(role_topics()[k].role, kSecurityRoles[k]);
  for (const TopicInfo& topic : kTopics) {
    bool published = false, subscribed = false;
    for (const RoleTopics& r : role_topics()) {
      published = published || lists(r.publish, topic.name);
      subscribed = subscribed || lists(r.subscribe, topic.name);
    }
    EXPECT_TRUE(published && subscribed) << topic.name;
  }
}

TEST(Security, OnlyTheSupervisorStartsThingsAndTheMonitorOnlyReads) {
  for (std::string_view topic : {kSetpointTopic.name, kDisturbanceTopic.name, kGrantTopic.name, kRunTopic.name}) {
    for (const RoleTopics& r : role_topics()) EXPECT_EQ(lists(r.publish, topic), r.role == "supervisor") << topic;
  }
  for (const RoleTopics& r : role_topics()) {
    EXPECT_EQ(lists(r.publish, kCommand1Topic.name), r.role == "agent1") << r.role;  // vehicle N's: agent N only
    EXPECT_EQ(lists(r.publish, kCommand2Topic.name), r.role == "agent2") << r.role;
    EXPECT_EQ(lists(r.publish, kMeasurement1Topic.name), r.role == "agent1") << r.role;
    EXPECT_EQ(lists(r.publish, kMeasurement2Topic.name), r.role == "agent2") << r.role;
  }
  EXPECT_TRUE(of("monitor").publish.empty());
  EXPECT_EQ(of("recorder").publish, (std::vector<std::string_view>{kRecordedTopic.name, kStatusTopic.name}));
  for (const RoleTopics& r : role_topics()) {
    EXPECT_EQ(lists(r.publish, kStatusTopic.name), r.role != "monitor") << r.role;
  }
}

TEST(Security, ARoleIsTheProcessKindAndItsVehicle) {
  EXPECT_EQ(security_role(Role::kPlant, 0), "plant");
  EXPECT_EQ(security_role(Role::kAgent, 2), "agent2");
  EXPECT_EQ(security_role(Role::kLauncher, 0), "monitor");
}

TEST(Security, AMissingFileOrAnUnknownRoleIsNamed) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "barsim-test-security";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "plant");
  for (const char* name :
       {"identity_ca.pem", "permissions_ca.pem", "governance.p7s", "plant/cert.pem", "plant/key.pem"}) {
    std::ofstream(dir / name) << "x";
  }
  try {
    security_files(dir, "plant");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "plant" / "permissions.p7s").string() + " is missing"));
  }
  std::ofstream(dir / "plant/permissions.p7s") << "x";
  EXPECT_EQ(security_files(dir, "plant").permissions, dir / "plant" / "permissions.p7s");
  try {
    security_files(dir, "pilot");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no identity for a role \"pilot\""));
  }
  try {
    check_security_files(security_files(dir, "plant"));
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is not a PEM certificate"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace barsim::dds
