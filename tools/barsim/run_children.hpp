// The processes of a barsim run: the plant, both agents (less one a bridge
// stands in for), the supervisor and the recorder, each on its middleware
// (--dds, --dds-for), and how they are stopped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {

/// The child that writes the run directory: stopped last.
inline constexpr std::string_view kRecorder = "recorder";

struct RunChildren {
  std::vector<std::unique_ptr<ChildProcess>> owned;
  std::vector<ChildProcess*> all;                    ///< the same, as stop_children takes them
  std::map<std::string, std::string> middleware_of;  ///< by child name, for summary.json
};

/// Starts the run's processes on the launcher's resolved configuration:
/// each on its file, or on the configuration of the same name (else
/// loopback) of its own middleware when --dds-for gives it the other one.
/// Throws UsageError for a --dds-for entry that names no role or no middleware.
RunChildren start_children(const RunOptions& o, const dds::NodeConfig& node);

/// A child that died by a signal barsim run did not send, as the run's
/// failure: "agent 2 (4312@host) died at step 2250: killed by signal 9 (SIGKILL)"
/// (no step while the plant's progress heard is none beyond step 0).
std::string died(const ChildProcess& child, std::int64_t step);

/// Stops the run's processes: SIGTERM to all but the recorder, then the
/// recorder once it had a moment to collect every state the plant sent.
void stop_the_run(std::vector<ChildProcess*>& children,
                  const std::function<void(const std::string&, const std::string&)>& sink);

}  // namespace barsim::cli
