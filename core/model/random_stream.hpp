// Counter-based random numbers: every draw is a pure function of (seed,
// source, step, slot), Philox4x64-10 of Random123 (Salmon, Moraes, Dror and
// Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC 2011) turned into
// normal deviates by the Box-Muller transform. Nothing is carried from one
// draw to the next, so a source's draws do not depend on which other sources
// exist, on the order they are drawn in, or on which process draws them
// (barsim sim and every node of a distributed run draw the same numbers).
#pragma once

#include <Random123/philox.h>
#include <Random123/boxmuller.hpp>
#include <array>
#include <cstdint>

namespace barsim {

/// The independent streams of a run: each noise source has its own, so
/// adding one (a wind, another vehicle's sensor) changes no other's draws.
enum class RandomSource : std::uint64_t {
  kSensorVehicle1 = 1,
  kSensorVehicle2 = 2,
  kWind = 3,
};

/// The stream of vehicle j's sensor (j = 0 for vehicle 1).
constexpr RandomSource sensor_source(int j) {
  return j == 0 ? RandomSource::kSensorVehicle1 : RandomSource::kSensorVehicle2;
}

/// One source's stream under one seed.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, RandomSource source) : key_{{seed, static_cast<std::uint64_t>(source)}} {}

  /// Four independent standard normal deviates for (step, slot): the same
  /// arguments always give the same numbers; slots let one step draw more
  /// than four.
  std::array<double, 4> normals(std::int64_t step, std::uint32_t slot) const {
    const r123::Philox4x64::ctr_type counter{{static_cast<std::uint64_t>(step), slot, 0, 0}};
    const r123::Philox4x64::ctr_type bits = r123::Philox4x64()(counter, key_);
    const r123::double2 a = r123::boxmuller(bits.v[0], bits.v[1]);
    const r123::double2 b = r123::boxmuller(bits.v[2], bits.v[3]);
    return {a.x, a.y, b.x, b.y};
  }

 private:
  r123::Philox4x64::key_type key_;
};

}  // namespace barsim
