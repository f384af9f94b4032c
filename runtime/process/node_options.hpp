// A node's options as the command line gives them, and what they resolve
// to: the run id, the middleware and its configuration, DDS Security's
// files (each option, else its environment variable, else the default),
// the scenario with the options' overrides, and the same options as
// arguments for another barsim program.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/transport/middleware.hpp"
#include "runtime/transport/security.hpp"

namespace barsim::dds {

struct NodeOptions {
  std::filesystem::path scenario;
  int domain = 0;
  /// The run to take part in. Empty: $BARSIM_RUN_ID; if that is empty too,
  /// the supervisor makes a new run and every other process joins the one
  /// run announced on the domain (and refuses if there are several).
  std::string run_id;
  std::optional<Middleware> middleware;  ///< --dds; empty: $BARSIM_DDS, else Cyclone DDS
  /// --dds-config: a file, or the name of a configuration of the project's
  /// (loopback, shm, compose); empty: $BARSIM_DDS_CONFIG, else loopback.
  std::string middleware_config;
  /// --security: a directory `barsim security init` made; the process uses
  /// its role's identity and permissions (DDS Security, docs/security.md).
  /// Empty: $BARSIM_SECURITY; if that is empty too, no security.
  std::filesystem::path security;
  /// The role whose files to use; empty: the process's own (a test tool
  /// plays another role with it).
  std::string security_role;
  ClockMode clock = ClockMode::kLockstep;
  double startup_timeout = 30.0;      ///< [s] wall clock, for other participants to appear
  double step_timeout = 10.0;         ///< [s] wall clock, for one step's answer
  std::optional<double> duration;     ///< overrides [simulation] duration [s]
  std::optional<std::uint64_t> seed;  ///< overrides [scenario] seed
  double liveliness_lease = 1.0;      ///< [s] a dead process is noticed within about this
  /// --rt-priority (the plant, the agents): SCHED_FIFO at this priority for
  /// the threads that carry the step, memory locked (runtime/process/realtime.hpp);
  /// 0: the normal scheduler.
  int rt_priority = 0;
};

/// A node's options resolved once, where its process starts: each option,
/// else its environment variable, else the default. Everything after reads
/// this, never the environment again.
struct NodeConfig {
  NodeOptions options;                           ///< as the command line gave them
  std::string run_id;                            ///< --run-id, else $BARSIM_RUN_ID; "" for none
  Middleware middleware = Middleware::kCyclone;  ///< --dds, else $BARSIM_DDS, else Cyclone DDS
  std::string middleware_config;                 ///< --dds-config, else $BARSIM_DDS_CONFIG, else "loopback"
  std::filesystem::path middleware_config_file;  ///< the file that names for the middleware
  std::filesystem::path security;                ///< --security, else $BARSIM_SECURITY; empty for none
};

/// Resolves the options. Throws UsageError naming the variable or the
/// configuration when one is not a valid value ($BARSIM_RUN_ID not a run
/// id, $BARSIM_DDS not a middleware, a configuration name with no file).
NodeConfig resolve_node_config(const NodeOptions& options);

/// The DDS Security files for a process of this role, if the configuration asks for security.
std::optional<SecurityFiles> node_security(const NodeConfig& config, Role role, int id);

/// A node's configuration as arguments for another barsim program (barsim
/// run's children), on the given middleware configuration file.
std::vector<std::string> node_arguments(const NodeConfig& config, const std::filesystem::path& middleware_config);

/// A value without '/' that does not end in ".xml" names one of the
/// project's configurations instead of a file.
bool names_a_config(const std::string& value);

/// "" if value is a configuration's name or an existing file, else the problem.
std::string middleware_config_problem(const std::string& value);

/// The project's configuration `name` for a middleware: <name> of
/// config/cyclonedds-<name>.xml or config/fastdds-<name>.xml, from the
/// installed prefix or the source tree. Throws UsageError when there is none.
std::filesystem::path named_config(const std::string& name, Middleware middleware);

/// The text of a middleware's configuration file. Throws when it is
/// missing, and UsageError when it is the other middleware's.
std::string read_middleware_config(const std::filesystem::path& path, Middleware middleware);

/// The scenario with the options' overrides applied.
Scenario load_node_scenario(const NodeOptions& options);

/// "pid@host".
std::string process_origin();

}  // namespace barsim::dds
