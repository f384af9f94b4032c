#include "runtime/messages.hpp"

namespace barsim::dds {

const char* clock_name(ClockMode clock) { return clock == ClockMode::kLockstep ? "lockstep" : "realtime"; }

}  // namespace barsim::dds
