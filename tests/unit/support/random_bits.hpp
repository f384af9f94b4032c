// Values with arbitrary bit patterns, for the tests that check a value
// travels bit for bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "core/model/linalg.hpp"

namespace barsim::test {

/// Any bit pattern that is a finite double, subnormals included.
inline double random_double(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) return d;
  }
}

inline Vector3 random_vector(std::mt19937_64& rng) {
  return {random_double(rng), random_double(rng), random_double(rng)};
}

}  // namespace barsim::test
