// How much measurement latency the sampled closed loop (sampled_loop.hpp)
// tolerates: the smallest whole number of control periods of latency at
// which it is no longer stable (spectral radius >= 1).
#pragma once

#include <optional>

#include "core/analysis/sampled_loop.hpp"

namespace barsim {

/// The latencies searched: every L from 0 to kDelayScanSteps, then, while
/// still stable, doubling up to kDelayMarginCap, bisecting the first
/// doubling that loses stability (this part assumes stability, once lost,
/// stays lost within the doubling: the delay line's eigenvalue problem grows
/// with L, and a scan of every L up to the cap would cost minutes).
inline constexpr int kDelayScanSteps = 32;
inline constexpr int kDelayMarginCap = 128;

struct DelayMargin {
  /// The smallest unstable latency [control periods]; 0 when the loop is
  /// unstable without latency; nothing when stable up to kDelayMarginCap.
  std::optional<int> steps;
  double spectral_radius_without_latency = 0.0;
};

DelayMargin delay_margin(const SampledLoop& loop);

}  // namespace barsim
