// Counter-based random numbers: every draw is a pure function of (seed,
// source, step, slot), Philox4x64-10 of Random123 (Salmon, Moraes, Dror and
// Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC 2011) turned into
// normal deviates by Boost's ziggurat (Marsaglia and Tsang, "The ziggurat
// method for generating random variables", 2000, as
// boost::random::normal_distribution implements it). Nothing is carried from
// one (step, slot) to the next, so a source's draws do not depend on which
// other sources exist, on the order they are drawn in, or on which process
// draws them (barsim sim and every node of a distributed run draw the same
// numbers).
#pragma once

#include <Random123/philox.h>

#include <array>
#include <boost/random/normal_distribution.hpp>
#include <cstdint>
#include <limits>

namespace barsim {

/// The independent streams of a run: each noise source has its own, so
/// adding one (a wind, another vehicle's sensor) changes no other's draws.
enum class RandomSource : std::uint64_t {
  kSensorVehicle1 = 1,
  kSensorVehicle2 = 2,
  kWind = 3,
  kCampaign = 4,  ///< a campaign's draws: step K is sample K, slot i its i-th [[vary]] (docs/campaigns.md)
};

/// The stream of vehicle j's sensor (j = 0 for vehicle 1).
constexpr RandomSource sensor_source(int j) {
  return j == 0 ? RandomSource::kSensorVehicle1 : RandomSource::kSensorVehicle2;
}

/// The 64-bit words of one (step, slot) of a stream, in order: Philox of the
/// counter (step, slot, block), four words per block. A uniform random bit
/// generator for Boost's distributions; it lives for one draw.
class CounterWords {
 public:
  using result_type = std::uint64_t;
  CounterWords(const r123::Philox4x64::key_type& key, std::int64_t step, std::uint32_t slot)
      : key_(key), counter_{{static_cast<std::uint64_t>(step), slot, 0, 0}} {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() {
    if (used_ == 4) {
      words_ = r123::Philox4x64()(counter_, key_);
      ++counter_.v[2];
      used_ = 0;
    }
    return words_.v[used_++];
  }

 private:
  r123::Philox4x64::key_type key_;
  r123::Philox4x64::ctr_type counter_;
  r123::Philox4x64::ctr_type words_{};
  int used_ = 4;
};

/// One source's stream under one seed.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, RandomSource source) : key_{{seed, static_cast<std::uint64_t>(source)}} {}

  /// N independent standard normal deviates for (step, slot): the same
  /// arguments always give the same numbers; slots let one step draw
  /// several independent sets.
  template <std::size_t N = 4>
  std::array<double, N> normals(std::int64_t step, std::uint32_t slot) const {
    CounterWords bits = words(step, slot);
    boost::random::normal_distribution<double> unit;
    std::array<double, N> out;
    for (double& x : out) x = unit(bits);
    return out;
  }

  /// The words of (step, slot), for a caller that draws a varying number of
  /// deviates from one set (boost::random::normal_distribution over them).
  CounterWords words(std::int64_t step, std::uint32_t slot) const { return CounterWords(key_, step, slot); }

 private:
  r123::Philox4x64::key_type key_;
};

}  // namespace barsim
