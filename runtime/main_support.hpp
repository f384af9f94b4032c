// The one place where a barsim process catches errors and turns them into
// an exit status and a message.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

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

/// Runs body and returns its status; prints "<program>: <error>" and
/// returns the matching status when it throws.
int run_main(const std::string& program, const std::function<int()>& body);
int run_main(const std::string& program, const std::function<void()>& body);

}  // namespace barsim::dds
