// The one place where a barsim process catches errors and turns them into
// an exit status and a message.
#pragma once

#include <functional>
#include <string>

#include "runtime/protocol/exit_status.hpp"

namespace barsim::dds {

/// Runs body and returns its status; prints "<program>: <error>" and
/// returns the matching status when it throws.
int run_main(const std::string& program, const std::function<int()>& body);
int run_main(const std::string& program, const std::function<void()>& body);

}  // namespace barsim::dds
