// The counter-based streams: reproducible, independent per source and slot,
// standard normal.
#include "core/model/random_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace barsim {
namespace {

TEST(RandomStream, SameArgumentsGiveTheSameNumbers) {
  const RandomStream a(7, RandomSource::kWind);
  const RandomStream b(7, RandomSource::kWind);
  EXPECT_EQ(a.normals(123, 2), b.normals(123, 2));
}

TEST(RandomStream, SeedsSourcesStepsAndSlotsGiveDifferentNumbers) {
  const RandomStream base(7, RandomSource::kWind);
  const auto reference = base.normals(5, 0);
  EXPECT_NE(RandomStream(8, RandomSource::kWind).normals(5, 0), reference);
  EXPECT_NE(RandomStream(7, RandomSource::kSensorVehicle1).normals(5, 0), reference);
  EXPECT_NE(base.normals(6, 0), reference);
  EXPECT_NE(base.normals(5, 1), reference);
}

TEST(RandomStream, DrawsAreStandardNormalAndUncorrelated) {
  const RandomStream s(42, RandomSource::kSensorVehicle2);
  constexpr int kSteps = 50000;
  double sum = 0, sum_sq = 0, lag_product = 0, previous = 0;
  int within_one_sigma = 0;
  for (int k = 0; k < kSteps; ++k) {
    for (const double x : s.normals(k, 0)) {
      sum += x;
      sum_sq += x * x;
      lag_product += x * previous;
      previous = x;
      if (std::abs(x) < 1.0) ++within_one_sigma;
    }
  }
  const double count = 4.0 * kSteps;
  // Sampling errors: mean 1/sqrt(N) = 0.0022, variance sqrt(2/N) = 0.0032.
  EXPECT_NEAR(sum / count, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / count, 1.0, 0.015);
  EXPECT_NEAR(lag_product / count, 0.0, 0.01);
  EXPECT_NEAR(within_one_sigma / count, 0.6827, 0.005);
}

}  // namespace
}  // namespace barsim
