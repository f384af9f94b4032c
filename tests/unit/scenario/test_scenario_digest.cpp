// The scenario's identity (core/scenario/scenario_digest): what a file says,
// not how it is written.
#include "core/scenario/scenario_digest.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

namespace barsim {
namespace {

std::string digest_of(std::string_view text) { return scenario_digest(toml::parse(text)); }

constexpr std::string_view kFile =
    "[world.bar]\nmass = 1.48\ninertia = 1.29\n\n[simulation]\ncontrol_period = 0.01\nduration = 20.0\n";

TEST(ScenarioDigest, IsSixteenHexadecimalDigits) {
  EXPECT_TRUE(std::regex_match(digest_of(kFile), std::regex("[0-9a-f]{16}"))) << digest_of(kFile);
}

TEST(ScenarioDigest, CommentsLayoutAndTheOrderOfKeysDoNotChangeIt) {
  const std::string_view rewritten =
      "# the same values\n[simulation]\nduration = 20.0   # s\ncontrol_period = 1e-2\n"
      "[world]\nbar = { inertia = 1.29, mass = 1.48 }\n";
  EXPECT_EQ(digest_of(rewritten), digest_of(kFile));
}

TEST(ScenarioDigest, AnyValueChangesIt) {
  EXPECT_NE(digest_of("[world.bar]\nmass = 1.48\ninertia = 1.29\n\n[simulation]\ncontrol_period = 0.01\n"
                      "duration = 20.000000000000004\n"),
            digest_of(kFile));
  EXPECT_NE(digest_of("[world.bar]\nmass = 1.49\ninertia = 1.29\n\n[simulation]\ncontrol_period = 0.01\n"
                      "duration = 20.0\n"),
            digest_of(kFile));
  EXPECT_NE(digest_of("[world.bar]\nmass = 1.48\ninertia = 1.29\n[simulation]\ncontrol_period = 0.01\n"),
            digest_of(kFile));
}

}  // namespace
}  // namespace barsim
