#include "runtime/protocol/command_statistics.hpp"

#include <string>

namespace barsim::dds {

void CommandStatistics::add(std::int64_t k, const PlantSample& next) {
  for (size_t j = 0; j < kVehicles; ++j) {
    ages_[j].add(next.held[j].age);
    if (next.held[j].step < k) ++misses_[j];
  }
  lateness_.add(next.lateness);
}

namespace {

/// Count, mean, median, 99th percentile and maximum [ms] of h, each key
/// prefixed, and its histogram.
nlohmann::json summary_of(const LatencyHistogram& h, const std::string& prefix) {
  nlohmann::json v = nlohmann::json::object();
  if (h.count() == 0) return v;
  v[prefix + "mean_ms"] = 1e3 * h.mean();
  v[prefix + "p50_ms"] = 1e3 * h.quantile(0.5);
  v[prefix + "p99_ms"] = 1e3 * h.quantile(0.99);
  v[prefix + "max_ms"] = 1e3 * h.max();
  v[prefix + "histogram"] = h.buckets_json();
  return v;
}

}  // namespace

nlohmann::json CommandStatistics::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (size_t j = 0; j < kVehicles; ++j) {
    nlohmann::json v = summary_of(ages_[j], "age_");
    v["deadline_misses"] = misses_[j];
    v["steps"] = ages_[j].count();
    out[std::to_string(j + 1)] = v;
  }
  return out;
}

nlohmann::json CommandStatistics::lateness_json() const {
  nlohmann::json v = summary_of(lateness_, "");
  v["steps"] = lateness_.count();
  return v;
}

}  // namespace barsim::dds
