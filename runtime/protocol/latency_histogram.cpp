#include "runtime/protocol/latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace barsim::dds {

std::size_t LatencyHistogram::bucket(std::uint64_t ns) {
  constexpr std::uint64_t kLinear = std::uint64_t{1} << kSubBits;
  if (ns < kLinear) return static_cast<std::size_t>(ns);
  const int exponent = static_cast<int>(std::bit_width(ns)) - 1;  // >= kSubBits
  const std::uint64_t sub = (ns >> (exponent - kSubBits)) - kLinear;
  const auto index = static_cast<std::size_t>(kLinear * static_cast<std::uint64_t>(exponent - kSubBits + 1) + sub);
  return std::min(index, kBuckets - 1);
}

double LatencyHistogram::upper_edge(std::size_t b) {
  constexpr std::size_t kLinear = std::size_t{1} << kSubBits;
  if (b < kLinear) return static_cast<double>(b + 1) * 1e-9;
  const std::size_t octave = b / kLinear - 1;  // 0 for [2^7, 2^8) ns
  const std::size_t sub = b % kLinear;
  const double width = std::ldexp(1.0, static_cast<int>(octave));
  return (static_cast<double>(kLinear + sub) + 1.0) * width * 1e-9;
}

void LatencyHistogram::add(double seconds) {
  const double s = std::max(0.0, seconds);
  const double ns = std::min(s * 1e9, 9e18);
  ++counts_[bucket(static_cast<std::uint64_t>(ns))];
  ++count_;
  sum_ += s;
  max_ = std::max(max_, s);
}

double LatencyHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += counts_[b];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return std::min(upper_edge(b), max_);
  }
  return max_;
}

nlohmann::json LatencyHistogram::buckets_json() const {
  nlohmann::json upper = nlohmann::json::array(), counts = nlohmann::json::array();
  for (std::size_t b = 0; b < kBuckets; ++b) {
    if (counts_[b] == 0) continue;
    upper.push_back(upper_edge(b) * 1e3);
    counts.push_back(counts_[b]);
  }
  return {{"upper_ms", upper}, {"count", counts}};
}

}  // namespace barsim::dds
