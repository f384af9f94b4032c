// What every call into Fast DDS needs: its error reported with the name of
// its return code, and seconds as its durations.
#pragma once

#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/core/policy/QosPolicies.hpp>

#include <string>
#include <string_view>

#include "runtime/transport/middleware.hpp"

namespace barsim::dds::fastdds {

class FastddsError : public MiddlewareError {
 public:
  using MiddlewareError::MiddlewareError;
};

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// "RETCODE_TIMEOUT", ...
std::string code_name(const ReturnCode& rc);

/// Throws FastddsError "what: <code name>" unless rc is RETCODE_OK.
void check(const ReturnCode& rc, std::string_view what);

/// p, or throws FastddsError "what: Fast DDS made none" when it is null.
template <typename T>
T* made(T* p, std::string_view what) {
  if (p == nullptr) throw FastddsError(std::string(what) + ": Fast DDS made none (its log says why)");
  return p;
}

/// Seconds to a Fast DDS duration (infinite for non-finite or huge values).
eprosima::fastrtps::Duration_t duration_from_seconds(double seconds);

}  // namespace barsim::dds::fastdds
