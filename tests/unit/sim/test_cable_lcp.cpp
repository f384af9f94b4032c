// core/sim/cable_lcp and core/sim/event_location: the complementarity
// problem of the cables' switching instants and the root finder that
// locates them.
#include "core/sim/cable_lcp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/sim/event_location.hpp"

namespace barsim {
namespace {

/// lambda >= 0, w = K lambda - q >= 0 and lambda' w = 0 over the cables that take part.
void expect_complementary(const CableLcp& p, const std::array<double, kVehicles>& lambda) {
  for (int i = 0; i < kVehicles; ++i) {
    if (!p.takes_part[i]) {
      EXPECT_EQ(lambda[i], 0.0);
      continue;
    }
    const double w = p.K[i][0] * lambda[0] + p.K[i][1] * lambda[1] - p.q[i];
    EXPECT_GE(lambda[i], 0.0);
    EXPECT_GE(w, -1e-12);
    EXPECT_NEAR(lambda[i] * w, 0.0, 1e-12);
  }
}

TEST(CableLcp, RandomPositiveDefiniteProblemsHaveComplementarySolutionsInEveryActiveSet) {
  std::mt19937 rng(33);
  std::normal_distribution<double> normal(0.0, 1.0);
  int sets_seen[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 2000; ++trial) {
    const double a = normal(rng), b = normal(rng), c = normal(rng);
    CableLcp p;
    // K = L L' + 0.1 I, symmetric positive definite.
    p.K[0][0] = a * a + 0.1;
    p.K[0][1] = p.K[1][0] = a * b;
    p.K[1][1] = b * b + c * c + 0.1;
    p.q = {normal(rng), normal(rng)};
    p.takes_part = {trial % 5 != 0, trial % 7 != 0};
    const auto lambda = solve_cable_lcp(p);
    expect_complementary(p, lambda);
    sets_seen[(lambda[0] > 0.0 ? 1 : 0) + (lambda[1] > 0.0 ? 2 : 0)]++;
  }
  for (const int seen : sets_seen) EXPECT_GT(seen, 50);
}

TEST(CableLcp, ANonFiniteProblemThrowsNamingItsValues) {
  CableLcp p{{{1.0, 0.0}, {0.0, 1.0}}, {std::nan(""), 1.0}};
  try {
    solve_cable_lcp(p);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("q = [nan, 1]"), std::string::npos) << e.what();
  }
}

TEST(EventLocation, FindsTheCrossingToTheToleranceOnItsHappenedSide) {
  const auto f = [](double t) { return std::expm1(3.0 * (t - 0.3)); };  // crosses at 0.3
  for (const double tolerance : {1e-3, 1e-9, 1e-15}) {
    int calls = 0;
    const auto counted = [&](double t) {
      ++calls;
      return f(t);
    };
    const double t = locate_crossing(counted, 0.0, f(0.0), 1.0, f(1.0), tolerance);
    EXPECT_GE(t, 0.3 - 1e-16);
    EXPECT_LE(t - 0.3, std::max(tolerance, 1e-16));
    EXPECT_LT(calls, 60);
  }
}

}  // namespace
}  // namespace barsim
