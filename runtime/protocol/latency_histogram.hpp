// A histogram of non-negative durations with bounded memory: exact count,
// mean, minimum and maximum, and quantiles to within 1/128 (0.8 %) of the
// value. Buckets are log-linear in nanoseconds (128 per power of two above
// 128 ns, one per nanosecond below), up to about 39 hours.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>

namespace barsim::dds {

class LatencyHistogram {
 public:
  void add(double seconds);
  std::uint64_t count() const { return count_; }
  double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  double max() const { return max_; }
  /// The q-quantile (0 <= q <= 1): the upper edge of its bucket, at most max().
  double quantile(double q) const;
  /// The non-empty buckets as {"upper_ms": [...], "count": [...]}.
  nlohmann::json buckets_json() const;

 private:
  static constexpr int kSubBits = 7;   // 128 sub-buckets per power of two
  static constexpr int kOctaves = 41;  // 2^7 .. 2^47 ns
  static constexpr std::size_t kBuckets = (1u << kSubBits) * (kOctaves + 1);
  static std::size_t bucket(std::uint64_t ns);
  static double upper_edge(std::size_t bucket);  ///< [s]

  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

}  // namespace barsim::dds
