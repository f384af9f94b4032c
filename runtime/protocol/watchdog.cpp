#include "runtime/protocol/watchdog.hpp"

#include <algorithm>

namespace barsim::dds {

double Watchdog::remaining() const {
  return std::max(0.0, std::chrono::duration<double>(deadline_ - Clock::now()).count());
}

Watchdog::Clock::duration Watchdog::to_duration(double seconds) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(seconds, 1e9)));
}

}  // namespace barsim::dds
