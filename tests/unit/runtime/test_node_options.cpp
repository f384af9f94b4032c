// A node's options resolved once (runtime/process/node_options.hpp): each
// option, else its environment variable, else the default; and the same
// configuration as a child's arguments. ctest runs each case in its own
// process, so the environment each case sets is its own.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "runtime/process/node_options.hpp"
#include "runtime/protocol/exit_status.hpp"

namespace barsim::dds {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class NodeConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"BARSIM_RUN_ID", "BARSIM_DDS", "BARSIM_DDS_CONFIG", "BARSIM_SECURITY"}) unsetenv(name);
  }
};

TEST_F(NodeConfigTest, WithoutOptionsOrEnvironmentItIsANewRunOnCycloneOnLoopback) {
  const NodeConfig config = resolve_node_config(NodeOptions{});
  EXPECT_EQ(config.run_id, "");
  EXPECT_EQ(config.middleware, Middleware::kCyclone);
  EXPECT_EQ(config.middleware_config, "loopback");
  EXPECT_EQ(config.middleware_config_file.filename(), "cyclonedds-loopback.xml");
  EXPECT_TRUE(std::filesystem::exists(config.middleware_config_file));
  EXPECT_TRUE(config.security.empty());
}

TEST_F(NodeConfigTest, TheEnvironmentFillsWhatTheOptionsLeaveOut) {
  setenv("BARSIM_RUN_ID", "run-from-env", 1);
  setenv("BARSIM_DDS", "fastdds", 1);
  setenv("BARSIM_SECURITY", "/tmp/ids", 1);
  const NodeConfig config = resolve_node_config(NodeOptions{});
  EXPECT_EQ(config.run_id, "run-from-env");
  EXPECT_EQ(config.middleware, Middleware::kFastdds);
  EXPECT_EQ(config.middleware_config_file.filename(), "fastdds-loopback.xml");
  EXPECT_EQ(config.security, "/tmp/ids");
}

TEST_F(NodeConfigTest, AnOptionWinsOverItsVariable) {
  setenv("BARSIM_RUN_ID", "run-from-env", 1);
  setenv("BARSIM_DDS", "fastdds", 1);
  setenv("BARSIM_DDS_CONFIG", "compose", 1);
  NodeOptions options;
  options.run_id = "run-from-option";
  options.middleware = Middleware::kCyclone;
  options.middleware_config = "loopback";
  const NodeConfig config = resolve_node_config(options);
  EXPECT_EQ(config.run_id, "run-from-option");
  EXPECT_EQ(config.middleware, Middleware::kCyclone);
  EXPECT_EQ(config.middleware_config_file.filename(), "cyclonedds-loopback.xml");
}

TEST_F(NodeConfigTest, TheNameShmIsEachMiddlewaresSharedMemoryConfiguration) {
  NodeOptions options;
  options.middleware_config = "shm";
  options.middleware = Middleware::kFastdds;
  EXPECT_EQ(resolve_node_config(options).middleware_config_file.filename(), "fastdds-shm.xml");
  options.middleware = Middleware::kCyclone;
  EXPECT_EQ(resolve_node_config(options).middleware_config_file.filename(), "cyclonedds-shm.xml");
}

TEST_F(NodeConfigTest, ResolvedOnceTheEnvironmentNoLongerMatters) {
  setenv("BARSIM_DDS", "fastdds", 1);
  const NodeConfig config = resolve_node_config(NodeOptions{});
  setenv("BARSIM_DDS", "cyclone", 1);
  EXPECT_EQ(config.middleware, Middleware::kFastdds);
  EXPECT_EQ(node_arguments(config, config.middleware_config_file)[4], "fastdds");
}

TEST_F(NodeConfigTest, ABadVariableIsRefusedNamingIt) {
  setenv("BARSIM_DDS", "zenoh", 1);
  EXPECT_THAT([] { resolve_node_config(NodeOptions{}); },
              ThrowsMessage<UsageError>(HasSubstr("$BARSIM_DDS is \"zenoh\": expected cyclone or fastdds")));
  unsetenv("BARSIM_DDS");
  setenv("BARSIM_RUN_ID", "no spaces allowed", 1);
  EXPECT_THAT([] { resolve_node_config(NodeOptions{}); }, ThrowsMessage<UsageError>(HasSubstr("$BARSIM_RUN_ID: ")));
}

TEST_F(NodeConfigTest, AConfigurationNameWithoutAFileIsRefused) {
  NodeOptions options;
  options.middleware_config = "nosuchname";
  EXPECT_THAT([&] { resolve_node_config(options); },
              ThrowsMessage<UsageError>(HasSubstr("there is no configuration named \"nosuchname\" for Cyclone DDS")));
}

TEST_F(NodeConfigTest, AChildGetsTheResolvedValuesAsExplicitArguments) {
  setenv("BARSIM_RUN_ID", "run-from-env", 1);
  setenv("BARSIM_SECURITY", "/tmp/ids", 1);
  NodeOptions options;
  options.scenario = "s.toml";
  options.domain = 7;
  options.duration = 2.5;
  const NodeConfig config = resolve_node_config(options);
  EXPECT_THAT(node_arguments(config, "/etc/c.xml"),
              ElementsAre("s.toml", "--domain", "7", "--dds", "cyclone", "--dds-config", "/etc/c.xml", "--clock",
                          "lockstep", "--startup-timeout", "30", "--step-timeout", "10", "--liveliness-lease", "1",
                          "--duration", "2.5", "--run-id", "run-from-env", "--security", "/tmp/ids"));
}

}  // namespace
}  // namespace barsim::dds
