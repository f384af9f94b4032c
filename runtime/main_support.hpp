// The one place where a barsim process catches errors and turns them into
// an exit status and a message.
#pragma once

#include <functional>
#include <string>

namespace barsim::dds {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitInvalidInput = 2;
inline constexpr int kExitInterrupted = 130;

/// Runs body; prints "<program>: <error>" and returns the matching status on failure.
int run_main(const std::string& program, const std::function<void()>& body);

}  // namespace barsim::dds
