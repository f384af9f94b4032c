#include "runtime/transport/fastdds/entities.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

namespace barsim::dds::fastdds {

std::string code_name(const ReturnCode& rc) {
  static constexpr std::array kNames{"RETCODE_OK",
                                     "RETCODE_ERROR",
                                     "RETCODE_UNSUPPORTED",
                                     "RETCODE_BAD_PARAMETER",
                                     "RETCODE_PRECONDITION_NOT_MET",
                                     "RETCODE_OUT_OF_RESOURCES",
                                     "RETCODE_NOT_ENABLED",
                                     "RETCODE_IMMUTABLE_POLICY",
                                     "RETCODE_INCONSISTENT_POLICY",
                                     "RETCODE_ALREADY_DELETED",
                                     "RETCODE_TIMEOUT",
                                     "RETCODE_NO_DATA",
                                     "RETCODE_ILLEGAL_OPERATION",
                                     "RETCODE_NOT_ALLOWED_BY_SECURITY"};
  return rc() < kNames.size() ? kNames[rc()] : fmt::format("return code {}", rc());
}

void check(const ReturnCode& rc, std::string_view what) {
  if (rc != ReturnCode::RETCODE_OK) throw FastddsError(fmt::format("{}: {}", what, code_name(rc)));
}

eprosima::fastrtps::Duration_t duration_from_seconds(double seconds) {
  if (!std::isfinite(seconds) || seconds > 1e9) {
    return eprosima::fastrtps::Duration_t(TIME_T_INFINITE_SECONDS, TIME_T_INFINITE_NANOSECONDS);
  }
  if (seconds <= 0.0) return eprosima::fastrtps::Duration_t(0, 0);
  const double whole = std::floor(seconds);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(whole),
                                        static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9)));
}

}  // namespace barsim::dds::fastdds
