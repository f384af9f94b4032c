// Command ages in bounded memory: exact count, mean and maximum, quantiles
// within a bucket (0.8 %) of the exact ones; and the summary's statistics.
#include "runtime/protocol/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "runtime/protocol/command_statistics.hpp"

namespace barsim::dds {
namespace {

TEST(LatencyHistogram, QuantilesAreWithinABucketOfTheExactOnes) {
  std::mt19937 random(7);
  std::lognormal_distribution<double> age(std::log(1e-3), 0.6);  // about a millisecond
  LatencyHistogram h;
  std::vector<double> all;
  for (int k = 0; k < 100000; ++k) {
    all.push_back(age(random));
    h.add(all.back());
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(h.count(), all.size());
  EXPECT_EQ(h.max(), all.back());
  double sum = 0.0;
  for (double a : all) sum += a;
  EXPECT_NEAR(h.mean(), sum / static_cast<double>(all.size()), 1e-15);
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = all[static_cast<size_t>(std::ceil(q * static_cast<double>(all.size()))) - 1];
    EXPECT_GE(h.quantile(q), exact) << q;  // the bucket's upper edge
    EXPECT_LE(h.quantile(q), exact * (1.0 + 1.0 / 128.0) + 1e-9) << q;
  }
  EXPECT_EQ(h.quantile(1.0), h.max());
}

TEST(LatencyHistogram, SmallLargeAndNegativeValuesLandInBuckets) {
  LatencyHistogram h;
  h.add(-1.0);   // a clock step: counted as 0
  h.add(50e-9);  // 50 ns: one bucket per nanosecond here
  h.add(1e6);    // beyond the last bucket: counted in it
  EXPECT_EQ(h.count(), 3u);
  EXPECT_NEAR(h.quantile(0.5), 51e-9, 1e-15);
  EXPECT_EQ(h.max(), 1e6);
  const nlohmann::json buckets = h.buckets_json();
  EXPECT_EQ(buckets["count"].size(), 3u);
  EXPECT_EQ(buckets["count"][0], 1);
}

TEST(CommandStatistics, CountsDeadlineMissesAndAgesPerVehicle) {
  CommandStatistics s;
  for (std::int64_t k = 0; k < 100; ++k) {
    PlantSample next;
    next.held[0] = HeldCommand{k, 1e-3, {}};                        // on time, 1 ms old
    next.held[1] = HeldCommand{k % 10 == 0 ? k - 1 : k, 2e-3, {}};  // every tenth a step late
    s.add(k, next);
  }
  const nlohmann::json j = s.to_json();
  EXPECT_EQ(j["1"]["deadline_misses"], 0);
  EXPECT_EQ(j["2"]["deadline_misses"], 10);
  EXPECT_EQ(j["1"]["steps"], 100);
  EXPECT_NEAR(j["1"]["age_mean_ms"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["2"]["age_max_ms"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j["2"]["age_p99_ms"].get<double>(), 2.0, 2.0 / 128.0);
  EXPECT_TRUE(j["1"].contains("age_histogram"));
}

TEST(CommandStatistics, SummarisesTheStepLatenessTheStatesCarry) {
  CommandStatistics s;
  for (std::int64_t k = 0; k < 100; ++k) {
    PlantSample next;
    next.lateness = k == 50 ? 3e-3 : 20e-6;  // one step 3 ms late, the others 20 us
    s.add(k, next);
  }
  const nlohmann::json j = s.lateness_json();
  EXPECT_EQ(j["steps"], 100);
  EXPECT_NEAR(j["max_ms"].get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(j["p50_ms"].get<double>(), 0.02, 0.02 / 128.0);
  EXPECT_NEAR(j["mean_ms"].get<double>(), (99 * 0.02 + 3.0) / 100.0, 1e-12);
  EXPECT_EQ(j["histogram"]["count"].size(), 2u);
}

}  // namespace
}  // namespace barsim::dds
