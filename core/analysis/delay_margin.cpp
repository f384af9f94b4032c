// The delay margin of the sampled closed loop: the smallest latency L (in
// control periods) at which the loop with a delay line of L measured
// signals has an eigenvalue on or outside the unit circle. No equation of
// the paper: a search over the sampled loop of sampled_loop.cpp.

#include "core/analysis/delay_margin.hpp"

#include <algorithm>

namespace barsim {
namespace {

bool stable_with(const SampledLoop& loop, int latency_steps) {
  return spectral_radius(discrete_loop(loop, latency_steps).A) < 1.0;
}

}  // namespace

DelayMargin delay_margin(const SampledLoop& loop) {
  DelayMargin out;
  out.spectral_radius_without_latency = spectral_radius(discrete_loop(loop, 0).A);
  if (out.spectral_radius_without_latency >= 1.0) {
    out.steps = 0;
    return out;
  }
  for (int L = 1; L <= kDelayScanSteps; ++L) {
    if (!stable_with(loop, L)) {
      out.steps = L;
      return out;
    }
  }
  int stable = kDelayScanSteps;
  int unstable = 0;
  for (int L = 2 * kDelayScanSteps; unstable == 0; L = std::min(2 * L, kDelayMarginCap)) {
    if (!stable_with(loop, L)) {
      unstable = L;
    } else if (L == kDelayMarginCap) {
      return out;  // stable up to the cap
    } else {
      stable = L;
    }
  }
  while (unstable - stable > 1) {
    const int middle = (stable + unstable) / 2;
    (stable_with(loop, middle) ? stable : unstable) = middle;
  }
  out.steps = unstable;
  return out;
}

}  // namespace barsim
