// summary.json of a campaign: Wilson intervals against published values,
// quantile bins that keep ties together, the sensitivity ranking, the worst
// samples and the counts of each outcome.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <stdexcept>

#include "core/study/campaign_summary.hpp"

namespace barsim {
namespace {

VariedValue number(double v) { return {fmt::format("{}", v), v}; }
VariedValue text(const std::string& t) { return {t, std::nullopt}; }

CampaignRow completed(std::int64_t sample, std::vector<VariedValue> values, bool success, double min_tension = 5.0) {
  CampaignRow r;
  r.sample = sample;
  r.seed = 1000 + static_cast<std::uint64_t>(sample);
  r.values = std::move(values);
  r.metrics = SampleMetrics{true, min_tension, 10.0, 4.0, 0.01};
  r.success = success;
  r.trajectory_sha256 = "ab";
  return r;
}

CampaignRow refused(std::int64_t sample, std::vector<VariedValue> values) {
  CampaignRow r;
  r.sample = sample;
  r.values = std::move(values);
  r.outcome = SampleOutcome::kRefused;
  r.reason = "world.bar.mass = -0.1 is invalid: expected > 0";
  return r;
}

TEST(WilsonInterval, MatchesPublishedValues) {
  // 8 of 10: [0.490, 0.943]; Newcombe (1998, Stat. Med. 17, 857), example 81 of 263: [0.2553, 0.3662].
  const ProportionInterval eight = wilson_interval(8, 10);
  EXPECT_NEAR(eight.low, 0.4902, 5e-4);
  EXPECT_NEAR(eight.high, 0.9433, 5e-4);
  const ProportionInterval newcombe = wilson_interval(81, 263);
  EXPECT_NEAR(newcombe.low, 0.2553, 5e-4);
  EXPECT_NEAR(newcombe.high, 0.3662, 5e-4);
}

TEST(WilsonInterval, IsExactAtNoneAndAllSuccessesAndUninformativeWithoutTrials) {
  const ProportionInterval none = wilson_interval(0, 10), all = wilson_interval(10, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 5e-4);  // z^2 / (n + z^2)
  EXPECT_NEAR(all.low, 0.7225, 5e-4);
  EXPECT_EQ(all.high, 1.0);
  const ProportionInterval empty = wilson_interval(0, 0);
  EXPECT_EQ(empty.low, 0.0);
  EXPECT_EQ(empty.high, 1.0);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 2), std::invalid_argument);
}

std::vector<std::pair<std::size_t, std::size_t>> spans(const std::vector<QuantileBin>& bins) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const QuantileBin& b : bins) out.emplace_back(b.first, b.last);
  return out;
}

using Spans = std::vector<std::pair<std::size_t, std::size_t>>;

TEST(QuantileBins, SplitDistinctValuesIntoEqualCounts) {
  EXPECT_EQ(spans(quantile_bins({1, 2, 3, 4, 5, 6, 7, 8, 9, 10})), (Spans{{0, 2}, {2, 4}, {4, 6}, {6, 8}, {8, 10}}));
  EXPECT_EQ(spans(quantile_bins({1, 2, 3, 4, 5, 6, 7})), (Spans{{0, 1}, {1, 3}, {3, 4}, {4, 6}, {6, 7}}));
  EXPECT_EQ(spans(quantile_bins({1, 2, 3})), (Spans{{0, 1}, {1, 2}, {2, 3}}));
  EXPECT_TRUE(quantile_bins({}).empty());
}

TEST(QuantileBins, KeepTiesTogetherMovingABoundaryToTheNearerEndOfItsRun) {
  // Boundaries 2, 4, 6, 8: 2 is inside the run of 1s [0, 4), as near its end as its start: the end;
  // 6 inside the 2s [4, 7): the end, 7; 8 inside the 3s [7, 9): the end, 9. Four bins remain.
  EXPECT_EQ(spans(quantile_bins({1, 1, 1, 1, 2, 2, 2, 3, 3, 4})), (Spans{{0, 4}, {4, 7}, {7, 9}, {9, 10}}));
  // One value: one bin.
  EXPECT_EQ(spans(quantile_bins({0.5, 0.5, 0.5, 0.5, 0.5, 0.5})), (Spans{{0, 6}}));
  // A run starting just before a boundary goes to the next bin whole.
  EXPECT_EQ(spans(quantile_bins({1, 2, 3, 3, 3, 3, 3, 3, 3, 4}, 2)), (Spans{{0, 2}, {2, 10}}));
}

TEST(CampaignSummary, CountsEveryOutcomeAndRefusedSamplesAreFailures) {
  std::vector<CampaignRow> rows;
  for (int k = 0; k < 8; ++k) rows.push_back(completed(k, {number(k)}, true));
  rows.push_back(refused(8, {number(-0.1)}));
  CampaignRow stopped = completed(9, {number(9)}, false);
  stopped.outcome = SampleOutcome::kStopped;
  stopped.reason = "cable 1 went slack";
  rows.push_back(stopped);
  const nlohmann::json s = summarize_campaign({"world.bar.mass"}, rows);
  EXPECT_EQ(s["samples"], 10);
  EXPECT_EQ(s["completed"], 8);
  EXPECT_EQ(s["stopped"], 1);
  EXPECT_EQ(s["refused"], 1);
  EXPECT_EQ(s["succeeded"], 8);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), 0.8);
  EXPECT_NEAR(s["wilson_95"]["low"].get<double>(), 0.4902, 5e-4);
  EXPECT_NEAR(s["wilson_95"]["high"].get<double>(), 0.9433, 5e-4);
}

TEST(CampaignSummary, ListsTheFailedSamplesFirstThenTheSmallestTensions) {
  std::vector<CampaignRow> rows;
  for (int k = 0; k < 14; ++k) rows.push_back(completed(k, {number(k)}, true, 20.0 - k));
  rows[3].success = false;
  rows[11] = refused(11, {text("\"kalman\"")});
  const nlohmann::json worst = summarize_campaign({"sensing.estimator"}, rows)["worst"];
  ASSERT_EQ(worst.size(), 10u);
  std::vector<std::int64_t> samples;
  for (const nlohmann::json& w : worst) samples.push_back(w["sample"]);
  // Failed 3 and 11 in sample order, then the successful ones by min_tension 20 - k, smallest first.
  EXPECT_EQ(samples, (std::vector<std::int64_t>{3, 11, 13, 12, 10, 9, 8, 7, 6, 5}));
  EXPECT_EQ(worst[1]["outcome"], "refused");
  EXPECT_EQ(worst[1]["reason"], "world.bar.mass = -0.1 is invalid: expected > 0");
  EXPECT_TRUE(worst[1]["min_tension"].is_null());
  EXPECT_EQ(worst[1]["values"]["sensing.estimator"], "\"kalman\"");
  EXPECT_EQ(worst[0]["outcome"], "completed");
  EXPECT_EQ(worst[0]["values"]["sensing.estimator"], 3.0);
  EXPECT_EQ(worst[0]["min_tension"], 17.0);
}

TEST(CampaignSummary, RanksTheKeyTheSuccessDependsOnFirst) {
  // Success when the mass is at most 2.5; the cable length and the estimator have no say.
  std::vector<CampaignRow> rows;
  const char* estimators[] = {"\"none\"", "\"kalman\""};
  for (int k = 0; k < 20; ++k) {
    const double mass = 0.5 + 0.25 * ((k * 7) % 20);  // 0.5 to 5.25, each once, shuffled
    rows.push_back(completed(k, {number(1.0 + 0.01 * k), number(mass), text(estimators[k % 2])}, mass <= 2.5));
  }
  const nlohmann::json s =
      summarize_campaign({"world.vehicle.1.cable_length", "world.bar.mass", "sensing.estimator"}, rows);
  EXPECT_EQ(s["most_influential"][0], "world.bar.mass");
  const nlohmann::json& mass = s["sensitivity"][1];
  EXPECT_EQ(mass["kind"], "numeric");
  ASSERT_EQ(mass["bins"].size(), 5u);
  EXPECT_EQ(mass["bins"][0]["low"], 0.5);
  EXPECT_EQ(mass["bins"][0]["high"], 1.25);
  EXPECT_EQ(mass["bins"][0]["samples"], 4);
  EXPECT_EQ(mass["bins"][0]["success_rate"], 1.0);
  EXPECT_EQ(mass["bins"][2]["success_rate"], 0.25);  // 2.5 of 2.5, 2.75, 3, 3.25
  EXPECT_EQ(mass["bins"][4]["success_rate"], 0.0);
  EXPECT_EQ(mass["spread"], 1.0);
  const nlohmann::json& estimator = s["sensitivity"][2];
  EXPECT_EQ(estimator["kind"], "categorical");
  ASSERT_EQ(estimator["values"].size(), 2u);
  EXPECT_EQ(estimator["values"][0]["value"], "\"none\"");
  EXPECT_EQ(estimator["values"][0]["samples"], 10);
  EXPECT_LT(estimator["spread"].get<double>(), mass["spread"].get<double>());
}

TEST(CampaignSummary, IsTheSameBytesForTheSameRowsAndSaysWhatARowLacks) {
  std::vector<CampaignRow> rows;
  for (int k = 0; k < 30; ++k) rows.push_back(completed(k, {number((k * 13) % 7)}, k % 3 != 0, 1.0 + k % 4));
  EXPECT_EQ(summarize_campaign({"control.k_r"}, rows).dump(2), summarize_campaign({"control.k_r"}, rows).dump(2));
  const nlohmann::json empty = summarize_campaign({"control.k_r"}, {});
  EXPECT_TRUE(empty["success_rate"].is_null());
  EXPECT_EQ(empty["wilson_95"]["high"], 1.0);
  EXPECT_TRUE(empty["sensitivity"][0]["bins"].empty());
  EXPECT_THROW(summarize_campaign({"control.k_r", "control.kp_x"}, rows), std::invalid_argument);
}

}  // namespace
}  // namespace barsim
