// append_shortest writes every double as fmt's "{}" does, byte for byte:
// trajectory.csv's bytes (and the campaign digests of them) depend on it.
#include "core/run/shortest_number.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace barsim {
namespace {

std::string shortest(double x) {
  fmt::memory_buffer out;
  append_shortest(out, x);
  return fmt::to_string(out);
}

TEST(ShortestNumber, WritesWhatFmtWrites) {
  const std::vector<double> special{0.0,
                                    -0.0,
                                    1.0,
                                    -1.0,
                                    0.1,
                                    130.0,
                                    1e15,
                                    1e16,
                                    9999999999999998.0,
                                    1.2345678901234567e16,
                                    1e-4,
                                    1.5e-4,
                                    9.99e-5,
                                    1e-5,
                                    1e100,
                                    1e-100,
                                    1.7976931348623157e308,
                                    std::numeric_limits<double>::min(),
                                    std::numeric_limits<double>::denorm_min(),
                                    5.980000000000004,
                                    6.391883838298926e-05,
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::quiet_NaN()};
  for (double x : special) EXPECT_EQ(shortest(x), fmt::format("{}", x)) << fmt::format("{}", x);
  std::mt19937_64 random(12345);
  std::uniform_real_distribution<double> decades(-30.0, 30.0);
  for (int k = 0; k < 200000; ++k) {
    const std::uint64_t bits = random();
    const double any = std::bit_cast<double>(bits);  // every exponent, subnormals, nan and inf among them
    const double scaled = std::pow(10.0, decades(random)) * ((bits & 1) != 0 ? -1.0 : 1.0);
    const double whole = std::round(scaled);
    for (double x : {any, scaled, whole}) {
      ASSERT_EQ(shortest(x), fmt::format("{}", x)) << "bits " << std::bit_cast<std::uint64_t>(x);
    }
  }
}

}  // namespace
}  // namespace barsim
