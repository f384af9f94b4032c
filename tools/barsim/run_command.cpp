// barsim run: the plant, both agents, the supervisor and the recorder as
// child processes on the configured (loopback) middleware config; progress on one
// line; every child stopped when one fails or on Ctrl-C.
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "core/run/run_recorder.hpp"
#include "core/run/run_summary.hpp"
#include "runtime/lifecycle.hpp"
#include "runtime/main_support.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"
#include "runtime/realtime.hpp"
#include "runtime/run_identity.hpp"
#include "runtime/run_lobby.hpp"
#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"
#include "tools/barsim/progress_line.hpp"
#include "tools/barsim/stability_gate.hpp"

namespace barsim::cli {
namespace {

/// The child that writes the run directory: stopped last.
constexpr std::string_view kRecorder = "recorder";

struct ChildSpec {
  std::string name;
  std::string role;  ///< as --dds-for names it
  std::string program;
  std::string log;
  std::vector<std::string> extra;
};

/// Each child's middleware: --dds, or --dds-for ROLE=IMPL. Throws UsageError
/// for an entry that names no role or no middleware.
std::map<std::string, dds::Middleware> middlewares_for(const RunOptions& o, const std::vector<ChildSpec>& specs) {
  std::map<std::string, dds::Middleware> chosen;
  for (const ChildSpec& spec : specs) chosen[spec.role] = dds::chosen_middleware(o.node);
  for (const std::string& entry : o.middleware_for) {
    const auto equals = entry.find('=');
    const std::string role = entry.substr(0, equals);
    const auto middleware =
        equals == std::string::npos ? std::nullopt : dds::middleware_named(entry.substr(equals + 1));
    if (!chosen.contains(role) || !middleware) {
      throw dds::UsageError(fmt::format(
          "--dds-for {}: expected ROLE=IMPL, ROLE one of plant, agent1, agent2, supervisor, recorder and IMPL cyclone "
          "or fastdds",
          entry));
    }
    chosen[role] = *middleware;
  }
  return chosen;
}

/// What the launcher sees of its run on the status topic, and of the runs
/// announced on its domain.
class RunMonitor {
 public:
  RunMonitor(const dds::NodeOptions& node, const std::filesystem::path& config)
      : participant_(
            dds::open_participant({node.domain, dds::read_middleware_config(config, dds::chosen_middleware(node)), 0.0,
                                   dds::chosen_middleware(node), dds::node_security(node, dds::Role::kLauncher, 0)})),
        runs_(participant_->create_reader(
            dds::kRunTopic, {.wake = dds::Wake::kBatch, .state_changes = true},
            [this](const dds::RunAnnouncement& m, const dds::SampleInfo& info) { lobby_.update(m, info); })),
        statuses_(joined(*participant_, node.run_id)
                      .create_reader(dds::kStatusTopic, {.wake = dds::Wake::kBatch, .state_changes = true},
                                     [this](const dds::StatusMessage& m, const dds::SampleInfo& info) {
                                       peers_.update(m, info);
                                       if (info.alive) heard_.insert(m.incarnation);
                                       if (!info.alive) heard_.erase(m.incarnation);
                                       if (m.role == dds::Role::kSupervisor && m.message.starts_with("phase: ")) {
                                         phase_ = m.message.substr(7);
                                       }
                                     })),
        progress_(
            participant_->create_reader(dds::kProgressTopic, {.wake = dds::Wake::kBatch},
                                        [this](const dds::Progress& m, const dds::SampleInfo&) { step_ = m.step; })) {}
  void poll() {
    runs_->take();
    statuses_->take();
    progress_->take();
  }
  /// Throws PlaceTaken if a run with this id is under way on the domain (its
  /// supervisor announced it, or its processes are there), once discovery
  /// has heard every writer it matched for a while (runtime/node.cpp).
  void refuse_a_run_id_in_use(const dds::NodeOptions& node, const dds::ShutdownSignals& signals) {
    dds::DiscoveryWait discovery;
    const dds::Watchdog bound(node.startup_timeout);
    for (;;) {
      poll();
      const std::int32_t heard = static_cast<std::int32_t>(lobby_.announcements() + heard_.size());
      if (discovery.settled(runs_->matched() + statuses_->matched(), heard)) break;
      if (bound.expired() || signals.received() != 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto taken = [&](const std::string& why) {
      return dds::PlaceTaken(
          fmt::format("barsim run: run {} on domain {} is taken: {}; give another --run-id, or none "
                      "for a new run",
                      node.run_id, node.domain, why));
    };
    if (const auto holder = lobby_.holder(node.run_id)) {
      throw taken(fmt::format("its supervisor is {} (scenario \"{}\")", holder->supervisor, holder->scenario));
    }
    if (peers_.anyone_present()) throw taken("its processes are on the domain, without a supervisor");
  }
  std::int64_t plant_step() const { return step_; }
  bool plant_running() const {
    return peers_.in_phase(dds::Role::kPlant, 0, {dds::Phase::kRunning, dds::Phase::kDone});
  }
  const std::string& phase() const { return phase_; }

 private:
  static dds::Participant& joined(dds::Participant& participant, const std::string& run_id) {
    participant.join_run(dds::run_partition(run_id));
    return participant;
  }
  std::unique_ptr<dds::Participant> participant_;
  dds::RunLobby lobby_;  ///< before the readers: their handlers use them
  dds::PeerTable peers_;
  std::set<std::uint32_t> heard_;      ///< the live status instances, by incarnation
  std::unique_ptr<dds::Reader> runs_;  ///< the lobby
  std::unique_ptr<dds::Reader> statuses_;
  std::unique_ptr<dds::Reader> progress_;
  std::int64_t step_ = -1;
  std::string phase_ = "starting";
};

std::string progress_text(const RunOptions& o, const Scenario& s, const RunMonitor& monitor, double wall_running) {
  const double h = s.simulation.control_period;
  const std::int64_t step = std::max<std::int64_t>(0, monitor.plant_step());
  const double t = static_cast<double>(step) * h;
  const std::string rtf = wall_running > 0.2 ? fmt::format("{:.1f}x real time", t / wall_running) : "";
  return fmt::format("[{}] t = {:.2f} / {:.2f} s  (step {} / {})  {}  phase: {}", dds::clock_name(o.node.clock), t,
                     static_cast<double>(s.simulation.steps()) * h, step, s.simulation.steps(), rtf,
                     monitor.plant_running() ? monitor.phase() : "starting");
}

/// The recorder writes summary.json (everything it learnt from the run); the
/// launcher then adds what only it knows (the analysis, each process's exit
/// status and peak memory) and writes the file again, atomically, before
/// judging the run by it (docs/runtime.md, "The run directory").
void complete_summary(nlohmann::json& summary, const RunOptions& o, const StabilityVerdict& stability,
                      const std::vector<std::unique_ptr<ChildProcess>>& children,
                      const std::map<std::string, std::string>& middleware_of) {
  stability.add_to_summary(summary);
  summary["secure"] = !dds::given_security(o.node).empty();  // DDS Security (docs/security.md)
  nlohmann::json processes = nlohmann::json::object();
  for (const auto& c : children) {
    processes[c->name()] = {{"exit_status", c->status() ? nlohmann::json(*c->status()) : nlohmann::json(nullptr)},
                            {"max_rss_mib", static_cast<double>(c->max_rss_kib()) / 1024.0},
                            {"dds", middleware_of.at(c->name())}};
  }
  summary["processes"] = processes;
}

/// A child that died by a signal barsim run did not send, as the run's
/// failure: "agent 2 (4312@host) died at step 2250: killed by signal 9 (SIGKILL)".
std::string died(const ChildProcess& child, std::int64_t step) {
  const std::string origin = dds::process_origin();
  const int signo = *child.killed_by();
  const char* abbreviation = sigabbrev_np(signo);
  return fmt::format("{} ({}@{}) died{}: killed by signal {} (SIG{})", child.name(), child.pid(),
                     origin.substr(origin.find('@') + 1), step >= 0 ? fmt::format(" at step {}", step) : "", signo,
                     abbreviation != nullptr ? abbreviation : "?");
}

/// Stops the run's processes: SIGTERM to all but the recorder, then the
/// recorder once it had a moment to collect every state the plant sent.
void stop_the_run(std::vector<ChildProcess*>& children,
                  const std::function<void(const std::string&, const std::string&)>& sink) {
  std::vector<ChildProcess*> recorder, others;
  for (ChildProcess* c : children) (c->name() == kRecorder ? recorder : others).push_back(c);
  stop_children(others, 10.0);
  for (ChildProcess* c : others) c->drain(sink);
  if (!wait_for_children(recorder, 5.0)) stop_children(recorder, 10.0);
  for (ChildProcess* c : recorder) c->drain(sink);
}

/// A run that failed is never "completed" or "interrupted" in its summary:
/// barsim run's own reason (a child that died, no progress, a child that
/// failed under a summary that says completed) replaces the recorder's word,
/// and a death is an incident (summary.json, events.csv).
void fail_the_summary(nlohmann::json& summary, const std::filesystem::path& events_csv,
                      const std::optional<std::string>& failure, const ChildProcess* failed, std::int64_t step,
                      const Scenario& s) {
  const std::string said = summary["status"].get<std::string>();
  std::string why;
  if (failure) {
    why = *failure;
  } else if (said != "completed") {
    return;  // the run failed, stopped or was interrupted as its processes said
  } else if (failed != nullptr) {
    why = fmt::format("{} exited with status {}{}", failed->name(), *failed->status(),
                      failed->last_lines().empty() ? "" : ": " + failed->last_lines().back());
  } else {
    why = fmt::format("the run directory holds {} of the run's {} steps, with {} ranges of rows missing",
                      summary["steps"].get<std::int64_t>(), s.simulation.steps(), summary["missing_rows"].size());
  }
  summary["status"] = "failed: " + why;
  if (failed == nullptr || !failed->killed_by()) return;
  // Before barsim run heard the plant's progress, the run's last row says when.
  const std::int64_t at = step >= 0 ? step : std::max<std::int64_t>(summary["steps"].get<std::int64_t>(), 0);
  const int vehicle = failed->name().starts_with("agent ") ? std::stoi(failed->name().substr(6)) : 0;
  const RunIncident died{at, static_cast<double>(at) * s.simulation.control_period, "died", vehicle, 0.0, why};
  summary["incidents"].push_back(incident_json(died));
  std::ofstream(events_csv, std::ios::app) << incident_row(died, "barsim run") << '\n';
}

}  // namespace

int run(const RunOptions& options) {
  RunOptions o = options;
  const bool run_id_given = !(o.node.run_id = dds::given_run_id(options.node)).empty();
  if (!run_id_given) o.node.run_id = dds::new_run_id();
  Scenario s = dds::load_node_scenario(o.node);
  const std::optional<StabilityVerdict> stability = stability_gate(s, o.allow_unstable, "run");
  if (!stability) return kExitRefusedUnstable;
  dds::ShutdownSignals signals;  // before any middleware thread exists
  const std::string given_config = dds::given_middleware_config(o.node);
  const std::filesystem::path config = std::filesystem::absolute(dds::middleware_config_path(o.node));
  dds::read_middleware_config(config, dds::chosen_middleware(o.node));  // fail early and clearly
  if (o.secure && dds::given_security(o.node).empty()) {                // the run's own identities
    o.node.security = std::filesystem::absolute(o.out / "security");
    make_security_directory(o.node.security, 30, o.node.domain);
  }
  if (o.rt && o.node.rt_priority == 0) o.node.rt_priority = kRtPriority;
  const dds::IdlePoller idle_poller(o.rt || o.poll_idle);
  dds::NodeOptions monitor_options = o.node;
  monitor_options.rt_priority = 0;  // barsim run's own participant carries no step
  RunMonitor monitor(monitor_options, config);
  // Before the run directory is touched: it may be the run's that holds the id.
  if (run_id_given) monitor.refuse_a_run_id_in_use(o.node, signals);  // a new random one is nobody's
  std::filesystem::create_directories(o.out / "logs");
  std::filesystem::remove(o.out / "summary.json");
  if (!o.quiet) fmt::print(stderr, "barsim run: run {} on domain {}\n", o.node.run_id, o.node.domain);

  const std::vector<ChildSpec> specs{
      {std::string(kRecorder), "recorder", "barsim-recorder", "recorder.log", {"--out", o.out.string()}},
      {"plant", "plant", "barsim-plant", "plant.log", {}},
      {"agent 1", "agent1", "barsim-uav-agent", "agent-1.log", {"--vehicle", "1"}},
      {"agent 2", "agent2", "barsim-uav-agent", "agent-2.log", {"--vehicle", "2"}},
      {"supervisor", "supervisor", "barsim-supervisor", "supervisor.log", {}},
  };
  const std::map<std::string, dds::Middleware> middlewares = middlewares_for(o, specs);
  std::map<std::string, std::string> middleware_of;  ///< by child name, for summary.json
  std::vector<std::unique_ptr<ChildProcess>> owned;
  std::vector<ChildProcess*> children;
  for (const ChildSpec& spec : specs) {
    if (o.external_agent && spec.name == fmt::format("agent {}", *o.external_agent)) continue;
    // A configuration's name gives every child that configuration of its
    // middleware. A file is one middleware's: a child on the other gets that
    // middleware's loopback configuration.
    dds::NodeOptions child = o.node;
    child.middleware = middlewares.at(spec.role);
    if (spec.role != "plant" && !spec.role.starts_with("agent")) child.rt_priority = 0;  // the step's processes only
    const bool own = *child.middleware == dds::chosen_middleware(o.node);
    const std::filesystem::path child_config =
        own ? config
            : dds::named_config(dds::names_a_config(given_config) ? given_config : "loopback", *child.middleware);
    middleware_of[spec.name] = dds::middleware_name(*child.middleware);
    std::vector<std::string> argv{sibling_program(spec.program).string()};
    for (const std::string& a : dds::node_arguments(child, child_config)) argv.push_back(a);
    argv.insert(argv.end(), spec.extra.begin(), spec.extra.end());
    owned.push_back(std::make_unique<ChildProcess>(spec.name, argv, o.out / "logs" / spec.log));
    children.push_back(owned.back().get());
  }

  if (o.external_agent) {
    fmt::print(stderr, "barsim run: waiting up to {} s for the bridge standing in for agent {} (domain {})\n",
               o.node.startup_timeout, *o.external_agent, o.node.domain);
  }
  ProgressLine progress;
  const auto sink = [&](const std::string& name, const std::string& line) {
    if (!o.quiet) progress.print(fmt::format("[{}] {}", name, line));
  };
  const auto started = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> running_since;
  const double stall_bound = o.node.startup_timeout * 2.0 + 3.0 * o.node.step_timeout + 10.0;
  auto last_progress = started;
  std::int64_t last_step = -2;
  ChildProcess* failed = nullptr;
  std::optional<std::string> failure;  ///< why barsim run itself ended the run (a death, a stall)
  int status = kExitOk;

  for (;;) {
    std::vector<pollfd> fds;
    for (ChildProcess* c : children) fds.push_back(pollfd{c->output_fd(), POLLIN, 0});
    poll(fds.data(), fds.size(), 100);
    for (ChildProcess* c : children) c->drain(sink);
    monitor.poll();
    const auto now = std::chrono::steady_clock::now();
    if (monitor.plant_running() && !running_since) running_since = now;
    if (monitor.plant_step() != last_step) {
      last_step = monitor.plant_step();
      last_progress = now;
    }
    if (!o.quiet) {
      const double wall = running_since ? std::chrono::duration<double>(now - *running_since).count() : 0.0;
      progress.update(progress_text(o, s, monitor, wall));
    }
    bool all_done = true;
    for (ChildProcess* c : children) {
      const std::optional<int> exit = c->poll_exit();
      if (!exit) {
        all_done = false;
      } else if (*exit != 0 && failed == nullptr) {
        failed = c;
        if (c->killed_by()) failure = died(*c, monitor.plant_step());
      }
    }
    if (signals.received() != 0) {
      progress.finish();
      fmt::print(stderr, "barsim run: stopping on signal {}\n", signals.received());
      stop_the_run(children, sink);
      status = kExitInterrupted;
      break;
    }
    if (failure) {
      // A child that died cannot end its part: nobody restarts it here
      // (docs/runtime.md, "barsim run"), so the run ends now, not after the
      // plant's --rejoin-timeout.
      progress.finish();
      fmt::print(stderr, "barsim run: {}; stopping the others\n", *failure);
      stop_the_run(children, sink);
      status = kExitFailure;
      break;
    }
    if (failed != nullptr) {
      progress.finish();
      // The others see the failure on the status topic and end by themselves
      // (the recorder writing what it has); then whatever is left is stopped.
      if (!wait_for_children(children, 5.0)) stop_children(children, 10.0);
      for (ChildProcess* c : children) c->drain(sink);
      const bool interrupted = *failed->status() == kExitInterrupted;
      fmt::print(stderr, "barsim run: {} {} (exit status {}){}\n", failed->name(),
                 interrupted ? "was interrupted" : "failed", *failed->status(),
                 failed->last_lines().empty() ? "" : ": " + failed->last_lines().back());
      status = interrupted ? kExitInterrupted : kExitFailure;
      break;
    }
    if (all_done) break;
    if (std::chrono::duration<double>(now - last_progress).count() > stall_bound) {
      progress.finish();
      failure = fmt::format("barsim run: no progress for {} s; stopped every process", stall_bound);
      fmt::print(stderr, "{}\n", *failure);
      stop_children(children, 5.0);
      status = kExitFailure;
      break;
    }
  }
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (std::filesystem::exists(o.out / "summary.json")) {
    nlohmann::json summary = nlohmann::json::parse(std::ifstream(o.out / "summary.json"));
    if (summary.value("run_id", "") != o.node.run_id) {
      fmt::print(stderr, "barsim run: {} holds the summary of run {}, not of this run {}\n", o.out.string(),
                 summary.value("run_id", "?"), o.node.run_id);
      return kExitFailure;
    }
    complete_summary(summary, o, *stability, owned, middleware_of);
    // Every process may have exited 0 and the run still not be whole.
    const bool whole =
        summary["status"] == "completed" && summary["steps"] == s.simulation.steps() && summary["missing_rows"].empty();
    if (status == kExitOk && !whole) {
      fmt::print(stderr, "barsim run: every process exited 0, but the run directory does not hold the whole run\n");
      status = kExitFailure;
    }
    // The verdict printed, summary.json's status and the exit status agree.
    if (status == kExitFailure)
      fail_the_summary(summary, o.out / "events.csv", failure, failed, monitor.plant_step(), s);
    write_json_file(o.out / "summary.json", summary);
    if (!o.quiet || status != kExitOk) {
      fmt::print("barsim run: run {} {} ({} steps, {:.0f} steps/s, {:.3f} s wall); wrote {}\n", o.node.run_id,
                 summary["status"].get<std::string>(), summary["steps"].get<std::int64_t>(),
                 summary["steps_per_second"].get<double>(), wall, o.out.string());
      if (summary["status"] == "completed") fmt::print("{}", outcome_text(summary));
    }
  } else if (status == kExitOk) {
    fmt::print(stderr, "barsim run: every process finished but {} has no summary.json\n", o.out.string());
    status = kExitFailure;
  }
  if (status == kExitOk && !o.no_plots) status = plot_after_run(o.out, "run", o.quiet);
  return status;
}

}  // namespace barsim::cli
