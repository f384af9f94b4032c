// Command latency, deadline and step lateness statistics of a run, from the
// states' bookkeeping (the recorder's, for summary.json), in bounded memory.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "core/model/parameters.hpp"
#include "runtime/protocol/latency_histogram.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::dds {

class CommandStatistics {
 public:
  /// next (state k+1, or the epilogue) tells which command was held over
  /// step k and how old it was (a command for an earlier step is a deadline
  /// miss), and how late the plant began step k.
  void add(std::int64_t k, const PlantSample& next);
  /// Per vehicle: deadline misses, steps, command age mean, median, 99th
  /// percentile and maximum [ms], and the age histogram.
  nlohmann::json to_json() const;
  /// The plant's step lateness: steps, mean, median, 99th percentile and maximum [ms], and the histogram.
  nlohmann::json lateness_json() const;

 private:
  std::array<LatencyHistogram, kVehicles> ages_;
  LatencyHistogram lateness_;
  std::array<std::int64_t, kVehicles> misses_{0, 0};
};

}  // namespace barsim::dds
