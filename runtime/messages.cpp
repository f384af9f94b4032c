#include "runtime/messages.hpp"

namespace barsim::dds {

bool terminal(Phase phase) {
  return phase == Phase::kDone || phase == Phase::kFailed || phase == Phase::kStopped || phase == Phase::kInterrupted;
}

const char* clock_name(ClockMode clock) { return clock == ClockMode::kLockstep ? "lockstep" : "realtime"; }

}  // namespace barsim::dds
