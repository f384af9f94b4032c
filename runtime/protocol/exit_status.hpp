// The exit statuses every barsim program ends with, and the error that
// means "arguments that cannot be used as given". Part of the protocol:
// barsim run and the tests judge a child by its exit status, and every
// layer may refuse its input with UsageError.
#pragma once

#include <stdexcept>

namespace barsim::dds {

/// Exit statuses shared by every barsim program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;          ///< the run failed
inline constexpr int kExitInvalidInput = 2;     ///< bad scenario or arguments; nothing started
inline constexpr int kExitRefusedUnstable = 3;  ///< the gains fail the stability analysis
inline constexpr int kExitInterrupted = 130;    ///< stopped by SIGINT or SIGTERM

/// Arguments that cannot be used as given (exit kExitInvalidInput; nothing started).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace barsim::dds
