#include "runtime/command_statistics.hpp"

namespace barsim::dds {

void CommandStatistics::add(std::int64_t k, const PlantSample& next) {
  for (size_t j = 0; j < kVehicles; ++j) {
    ages_[j].add(next.held[j].age);
    if (next.held[j].step < k) ++misses_[j];
  }
}

nlohmann::json CommandStatistics::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (size_t j = 0; j < kVehicles; ++j) {
    const LatencyHistogram& a = ages_[j];
    nlohmann::json v{{"deadline_misses", misses_[j]}, {"steps", a.count()}};
    if (a.count() > 0) {
      v["age_mean_ms"] = 1e3 * a.mean();
      v["age_p50_ms"] = 1e3 * a.quantile(0.5);
      v["age_p99_ms"] = 1e3 * a.quantile(0.99);
      v["age_max_ms"] = 1e3 * a.max();
      v["age_histogram"] = a.buckets_json();
    }
    out[std::to_string(j + 1)] = v;
  }
  return out;
}

}  // namespace barsim::dds
