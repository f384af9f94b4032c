// What every barsim process shares: its options, its participant (on the
// configured DDS config, never Cyclone's defaults), an event loop over one
// waitset, its status, and bounded waits.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "runtime/convert.hpp"
#include "runtime/signals.hpp"
#include "runtime/topics.hpp"
#include "runtime/watchdog.hpp"

namespace CLI {
class App;
}

namespace barsim::dds {

enum class ClockMode { kLockstep, kRealtime };
const char* clock_name(ClockMode clock);

struct NodeOptions {
  std::filesystem::path scenario;
  int domain = 0;
  std::filesystem::path dds_config;  ///< empty: $BARSIM_DDS_CONFIG, else the project's loopback config
  ClockMode clock = ClockMode::kLockstep;
  double startup_timeout = 30.0;     ///< [s] wall clock, for other participants to appear
  double step_timeout = 10.0;        ///< [s] wall clock, for one step's answer
  std::optional<double> duration;    ///< overrides [simulation] duration [s]
};

/// Adds --domain, --dds-config, --clock, --startup-timeout, --step-timeout,
/// --duration and the SCENARIO positional.
void add_node_options(CLI::App& app, NodeOptions& options);

/// The DDS configuration file to use and its text. Throws when it is missing.
std::filesystem::path dds_config_path(const NodeOptions& options);
std::string read_dds_config(const std::filesystem::path& path);

/// The scenario with the options' overrides applied.
Scenario load_node_scenario(const NodeOptions& options);

/// "pid@host".
std::string process_origin();

class Node {
 public:
  /// role is ROLE_*, id the vehicle id for agents (0 otherwise).
  Node(const NodeOptions& options, ShutdownSignals& signals, int role, int id, std::string name);

  Participant& participant() { return participant_; }
  const std::string& name() const { return name_; }
  const std::string& origin() const { return origin_; }

  /// How a subscription's samples reach its handler.
  enum class Wake {
    kOnData,  ///< the waitset wakes as soon as a sample arrives
    kBatch,   ///< samples wait in the reader and are handled at every pump (a passive consumer)
  };

  /// Calls handler for every sample the subscription receives while pumping.
  template <typename T, typename Handler>
  void on(Subscription<T>& subscription, Handler handler, Wake wake = Wake::kOnData) {
    const dds_attach_t token = static_cast<dds_attach_t>(handlers_.size());
    handlers_.push_back([&subscription, handler]() mutable { subscription.reader().take_each(handler); });
    if (wake == Wake::kOnData) {
      waitset_.attach(subscription.condition(), token);
    } else {
      batched_.push_back(token);
    }
  }

  /// Waits once (at most timeout seconds), runs the handlers of whatever
  /// triggered, then those of every batched subscription.
  void pump(double timeout);

  /// Pumps until done() holds. Throws Interrupted on a shutdown signal and
  /// WatchdogExpired with "<name>: <what()>" after timeout seconds.
  template <typename Done, typename Describe> void wait_until(Done done, double timeout, Describe what) {
    Watchdog watchdog(timeout);
    while (!done()) {
      if (shutdown_requested()) throw Interrupted(name_ + ": interrupted by a signal");
      if (watchdog.expired()) throw WatchdogExpired(name_ + ": " + what());
      pump(watchdog.remaining());
    }
  }

  bool shutdown_requested() const { return shutdown_.triggered(); }
  void publish_status(int phase, std::int64_t step, const std::string& message);
  std::uint32_t incarnation() const { return incarnation_; }

 private:
  std::string name_;
  std::string origin_;
  int role_;
  int id_;
  std::uint32_t incarnation_;
  Participant participant_;
  GuardCondition shutdown_;
  WaitSet waitset_;
  std::vector<std::function<void()>> handlers_;
  std::vector<dds_attach_t> batched_;
  Publication<barsim_msg_Status> status_;
};

/// Throws std::runtime_error naming the first difference between the run
/// the supervisor announced and this process's own scenario and clock.
void check_run_info(const RunAnnouncement& run, const Scenario& scenario, ClockMode clock,
                    const std::string& who);

}  // namespace barsim::dds
