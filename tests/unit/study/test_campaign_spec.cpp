// A campaign file's checks: each mistake refused with the file, the line of
// its [[vary]] and what was expected, before anything runs.
#include "core/study/campaign_spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/study/campaign_sample.hpp"
#include "tests/unit/support/scenario_errors.hpp"

namespace barsim {
namespace {

using test::scenario_error_of;
using testing::HasSubstr;

std::filesystem::path scenarios() {
  return std::filesystem::path(BARSIM_SOURCE_DIR) / "tests" / "integration" / "scenarios";
}

std::string quick_text() {
  std::ifstream in(scenarios() / "quick.toml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A campaign of quick.toml with these [[vary]] tables (from line 4 on).
std::string campaign_text(const std::string& vary) {
  return "scenario = \"quick.toml\"\nsamples = 4\nseed = 3\n" + vary;
}

CampaignSpec spec_of(const std::string& vary) { return parse_campaign(campaign_text(vary), "c.toml", scenarios()); }

Campaign campaign_of(const std::string& vary) { return Campaign(spec_of(vary), quick_text()); }

TEST(CampaignSpec, ReadsTheFile) {
  const CampaignSpec s = spec_of(
      "[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2\n"
      "[[vary]]\nkey = \"control.k_r\"\ndistribution = \"normal\"\nmean = 6.0\nstd = 0.5\n"
      "[criteria]\nconverged = true\nmin_tension = 1.0\n");
  EXPECT_EQ(s.samples, 4);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.scenario, scenarios() / "quick.toml");
  ASSERT_EQ(s.vary.size(), 2u);
  EXPECT_EQ(s.vary[0].line, 4);
  EXPECT_EQ(s.vary[0].high, 2.0);
  EXPECT_EQ(s.vary[1].distribution, Distribution::kNormal);
  EXPECT_EQ(s.keys(), (std::vector<std::string>{"world.bar.mass", "control.k_r"}));
  EXPECT_TRUE(s.criteria.converged);
  EXPECT_EQ(s.criteria.min_tension, 1.0);
  EXPECT_FALSE(s.criteria.max_tilt_deg);
}

TEST(CampaignSpec, RefusesAnUnknownKeyNamingItsLine) {
  EXPECT_THAT(
      scenario_error_of([] {
        spec_of(
            "[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"uniform\"\n"
            "low = 1.0\nhigh = 2.0\nsigma = 3.0\n");
      }),
      HasSubstr("c.toml:9: [[vary]] 1 (world.bar.mass): unknown key sigma (expected key, distribution, low, high)"));
  EXPECT_THAT(scenario_error_of([] { spec_of("sampels = 3\n"); }), HasSubstr("c.toml:4: unknown key sampels"));
  EXPECT_THAT(scenario_error_of([] { spec_of("[criteria]\nconverged = true\nmax_tilt = 3.0\n"); }),
              HasSubstr("c.toml:6: [criteria]: unknown key max_tilt"));
}

TEST(CampaignSpec, DigestsEverySampleUnlessToldNot) {
  EXPECT_TRUE(spec_of("").digest);
  EXPECT_FALSE(spec_of("digest = false\n").digest);
  EXPECT_THAT(scenario_error_of([] { spec_of("digest = \"no\"\n"); }),
              HasSubstr("c.toml:4: digest must be true or false, got 'no'"));
}

TEST(CampaignSpec, RefusesANegativeStd) {
  EXPECT_THAT(scenario_error_of([] {
                spec_of("\n[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"normal\"\nmean = 1.5\nstd = -1\n");
              }),
              HasSubstr("c.toml:9: [[vary]] 1 (world.bar.mass): std must be >= 0, got -1"));
}

TEST(CampaignSpec, RefusesLowAboveHigh) {
  EXPECT_THAT(scenario_error_of([] {
                spec_of("[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"uniform\"\nlow = 3.0\nhigh = 2.0\n");
              }),
              HasSubstr("c.toml:7: [[vary]] 1 (world.bar.mass): low must be <= high, got low 3 > high 2"));
}

TEST(CampaignSpec, RefusesEmptyValuesAndUnknownDistributions) {
  EXPECT_THAT(
      scenario_error_of([] { spec_of("[[vary]]\nkey = \"control.k_r\"\ndistribution = \"list\"\nvalues = []\n"); }),
      HasSubstr("c.toml:7: [[vary]] 1 (control.k_r): values must not be empty"));
  EXPECT_THAT(scenario_error_of([] { spec_of("[[vary]]\nkey = \"control.k_r\"\ndistribution = \"gauss\"\n"); }),
              HasSubstr("c.toml:6: [[vary]] 1 (control.k_r): distribution gauss is unknown"));
  EXPECT_THAT(
      scenario_error_of([] { spec_of("[[vary]]\nkey = \"control.k_r\"\ndistribution = \"uniform\"\nlow = 1.0\n"); }),
      HasSubstr("c.toml:4: [[vary]] 1 (control.k_r): uniform needs high"));
}

TEST(CampaignSpec, RefusesATomlSyntaxErrorWithItsLine) {
  EXPECT_THAT(scenario_error_of([] { spec_of("[[vary]\n"); }), HasSubstr("c.toml:4:"));
}

TEST(Campaign, RefusesAKeyTheScenarioDoesNotHave) {
  EXPECT_THAT(scenario_error_of([] {
                campaign_of("[[vary]]\nkey = \"control.k_q\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n");
              }),
              HasSubstr("c.toml:4: [[vary]] 1 (control.k_q): the value 1.0 makes the scenario refuse itself: "));
  EXPECT_THAT(scenario_error_of([] {
                campaign_of("[[vary]]\nkey = \"world.vehicle[3].mass\"\ndistribution = \"list\"\nvalues = [1.0]\n");
              }),
              HasSubstr("c.toml:4: [[vary]] 1 (world.vehicle[3].mass): key world.vehicle[3].mass: the scenario has no "
                        "[[vehicle]] entry with id = 3"));
}

TEST(Campaign, RefusesARepresentativeValueTheScenarioRefuses) {
  const std::string message = scenario_error_of([] {
    campaign_of(
        "[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n"
        "[[vary]]\nkey = \"world.vehicle.2.mass\"\ndistribution = \"normal\"\nmean = -1.0\nstd = 0.1\n");
  });
  EXPECT_THAT(message, HasSubstr("c.toml:9: [[vary]] 2 (world.vehicle.2.mass): the value -1.0 makes the scenario "
                                 "refuse itself: scenario.toml"));
  EXPECT_THAT(scenario_error_of([] {
                campaign_of(
                    "[[vary]]\nkey = \"world.vehicle[1].drag_model\"\ndistribution = \"choice\"\n"
                    "values = [\"quadratic\", \"rk4\"]\n");
              }),
              HasSubstr("c.toml:4: [[vary]] 1 (world.vehicle[1].drag_model): the value \"rk4\" makes the scenario "
                        "refuse itself"));
}

TEST(Campaign, RefusesARelativeNormalOnAKeyTheScenarioLeavesOut) {
  EXPECT_THAT(scenario_error_of([] {
                campaign_of("[[vary]]\nkey = \"analysis.lambda\"\ndistribution = \"relative_normal\"\nstd = 0.1\n");
              }),
              HasSubstr("c.toml:4: [[vary]] 1 (analysis.lambda): relative_normal needs the scenario's own number for "
                        "the key; scenario.toml does not set it"));
}

TEST(CampaignSpec, RelocatesTheScenarioLine) {
  const CampaignSpec s = spec_of("# the end\n");
  EXPECT_EQ(relocated_campaign_text(s, "scenario.toml"),
            "scenario = \"scenario.toml\"\nsamples = 4\nseed = 3\n# the end\n");
}

}  // namespace
}  // namespace barsim
