// barsim run: the plant, both agents, the supervisor and the recorder as
// child processes on the configured (loopback) middleware config; progress on one
// line; every child stopped when one fails or on Ctrl-C.
#include <poll.h>

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <optional>

#include "core/run/run_outcome.hpp"
#include "core/run/run_recorder.hpp"
#include "core/run/run_summary.hpp"
#include "runtime/process/main_support.hpp"
#include "runtime/process/node.hpp"
#include "runtime/process/realtime.hpp"
#include "runtime/protocol/run_identity.hpp"
#include "tools/barsim/commands.hpp"
#include "tools/barsim/progress_line.hpp"
#include "tools/barsim/run_children.hpp"
#include "tools/barsim/run_monitor.hpp"
#include "tools/barsim/stability_gate.hpp"

namespace barsim::cli {
namespace {

/// The recorder writes summary.json (everything it learnt from the run); the
/// launcher then adds what only it knows (the analysis, each process's exit
/// status and peak memory) and writes the file again, atomically, before
/// judging the run by it (docs/runtime.md, "The run directory").
void complete_summary(nlohmann::json& summary, const dds::NodeConfig& node, const StabilityVerdict& stability,
                      const std::vector<std::unique_ptr<ChildProcess>>& children,
                      const std::map<std::string, std::string>& middleware_of) {
  stability.add_to_summary(summary);
  summary["secure"] = !node.security.empty();  // DDS Security (docs/security.md)
  nlohmann::json processes = nlohmann::json::object();
  for (const auto& c : children) {
    processes[c->name()] = {{"exit_status", c->status() ? nlohmann::json(*c->status()) : nlohmann::json(nullptr)},
                            {"max_rss_mib", static_cast<double>(c->max_rss_kib()) / 1024.0},
                            {"dds", middleware_of.at(c->name())}};
  }
  summary["processes"] = processes;
}

/// A run that failed is never completed or interrupted in its summary:
/// barsim run's own reason (a child that died, no progress, a child that
/// failed under a summary that says completed) replaces the recorder's
/// outcome, and a death is an incident (summary.json, events.csv).
void fail_the_outcome(RunOutcome& outcome, const nlohmann::json& summary, const std::filesystem::path& events_csv,
                      const std::optional<std::string>& failure, const ChildProcess* failed, std::int64_t step,
                      const Scenario& s) {
  std::string why;
  if (failure) {
    why = *failure;
  } else if (outcome.status != RunStatus::kCompleted) {
    return;  // the run failed, stopped or was interrupted as its processes said
  } else if (failed != nullptr) {
    why = fmt::format("{} exited with status {}{}", failed->name(), *failed->status(),
                      failed->last_lines().empty() ? "" : ": " + failed->last_lines().back());
  } else {
    why = fmt::format("the run directory holds {} of the run's {} steps, with {} ranges of rows missing",
                      summary["steps"].get<std::int64_t>(), s.simulation.steps(), summary["missing_rows"].size());
  }
  outcome.status = RunStatus::kFailed;
  outcome.failed_process = failed != nullptr ? std::optional(failed->name()) : std::nullopt;
  outcome.reason = why;
  if (failed == nullptr || !failed->killed_by()) return;
  // Before barsim run heard the plant's progress beyond the first state
  // (reports come every 250 lockstep steps), the run's last row says when.
  const std::int64_t at = step > 0 ? step : std::max<std::int64_t>(summary["steps"].get<std::int64_t>(), 0);
  const int vehicle = failed->name().starts_with("agent ") ? std::stoi(failed->name().substr(6)) : 0;
  const RunIncident died{at, static_cast<double>(at) * s.simulation.control_period, "died", vehicle, 0.0, why};
  outcome.incidents.push_back(died);
  std::ofstream(events_csv, std::ios::app) << incident_row(died, "barsim run") << '\n';
}

/// One barsim run from start to verdict: prepare() before any child exists,
/// start() the children, supervise() them until the run ends, then finish()
/// its summary.
class RunLaunch {
 public:
  RunLaunch(const RunOptions& o, const dds::NodeConfig& node, bool run_id_given, const Scenario& s,
            const StabilityVerdict& stability)
      : o_(o), run_id_given_(run_id_given), s_(s), stability_(stability), node_(node) {}

  int execute() {
    prepare();
    start();
    return finish(supervise());
  }

 private:
  using Clock = std::chrono::steady_clock;

  /// The middleware configuration, the run's identities, the real-time
  /// options, the monitor and the run directory.
  void prepare() {
    node_.middleware_config_file = std::filesystem::absolute(node_.middleware_config_file);
    dds::read_middleware_config(node_.middleware_config_file, node_.middleware);  // fail early and clearly
    if (o_.secure && node_.security.empty()) {                                    // the run's own identities
      node_.security = std::filesystem::absolute(o_.out / "security");
      make_security_directory(node_.security, 30, node_.options.domain);
    }
    if (o_.rt && node_.options.rt_priority == 0) node_.options.rt_priority = kRtPriority;
    idle_poller_.emplace(o_.rt || o_.poll_idle);
    dds::NodeConfig monitor = node_;
    monitor.options.rt_priority = 0;  // barsim run's own participant carries no step
    monitor_.emplace(monitor);
    // Before the run directory is touched: it may be the run's that holds the id.
    if (run_id_given_) monitor_->refuse_a_run_id_in_use(node_, signals_);  // a new random one is nobody's
    std::filesystem::create_directories(o_.out / "logs");
    std::filesystem::remove(o_.out / "summary.json");
    if (!o_.quiet) fmt::print(stderr, "barsim run: run {} on domain {}\n", node_.run_id, node_.options.domain);
  }

  void start() {
    children_ = start_children(o_, node_);
    if (o_.external_agent) {
      fmt::print(stderr, "barsim run: waiting up to {} s for the bridge standing in for agent {} (domain {})\n",
                 node_.options.startup_timeout, *o_.external_agent, node_.options.domain);
    }
    started_ = Clock::now();
    last_progress_ = started_;
    stall_bound_ = node_.options.startup_timeout * 2.0 + 3.0 * node_.options.step_timeout + 10.0;
  }

  /// Polls the children and the monitor until the run ends; its exit status.
  int supervise() {
    for (;;) {
      std::vector<pollfd> fds;
      for (ChildProcess* c : children_.all) fds.push_back(pollfd{c->output_fd(), POLLIN, 0});
      poll(fds.data(), fds.size(), 100);
      for (ChildProcess* c : children_.all) c->drain(sink());
      monitor_->poll();
      const auto now = Clock::now();
      follow_progress(now);
      const bool all_done = collect_exits();
      if (const std::optional<int> status = ended(all_done, now)) return *status;
    }
  }

  void follow_progress(Clock::time_point now) {
    if (monitor_->plant_running() && !running_since_) running_since_ = now;
    if (monitor_->plant_step() != last_step_) {
      last_step_ = monitor_->plant_step();
      last_progress_ = now;
    }
    if (!o_.quiet) {
      const double wall = running_since_ ? std::chrono::duration<double>(now - *running_since_).count() : 0.0;
      progress_.update(progress_text(o_, s_, *monitor_, wall));
    }
  }

  /// Notes the first child that failed; whether every child has exited.
  bool collect_exits() {
    bool all_done = true;
    for (ChildProcess* c : children_.all) {
      const std::optional<int> exit = c->poll_exit();
      if (!exit) {
        all_done = false;
      } else if (*exit != 0 && failed_ == nullptr) {
        failed_ = c;
        if (c->killed_by()) failure_ = died(*c, monitor_->plant_step());
      }
    }
    return all_done;
  }

  /// The exit status once the run is over (a signal, a death, a failure,
  /// every child done, a stall), else nothing.
  std::optional<int> ended(bool all_done, Clock::time_point now) {
    if (signals_.received() != 0) {
      progress_.finish();
      fmt::print(stderr, "barsim run: stopping on signal {}\n", signals_.received());
      stop_the_run(children_.all, sink());
      return kExitInterrupted;
    }
    if (failure_) {
      // A child that died cannot end its part: nobody restarts it here
      // (docs/runtime.md, "barsim run"), so the run ends now, not after the
      // plant's --rejoin-timeout.
      progress_.finish();
      fmt::print(stderr, "barsim run: {}; stopping the others\n", *failure_);
      stop_the_run(children_.all, sink());
      return kExitFailure;
    }
    if (failed_ != nullptr) return after_a_failure();
    if (all_done) return kExitOk;
    if (std::chrono::duration<double>(now - last_progress_).count() > stall_bound_) {
      progress_.finish();
      failure_ = fmt::format("barsim run: no progress for {} s; stopped every process", stall_bound_);
      fmt::print(stderr, "{}\n", *failure_);
      stop_children(children_.all, 5.0);
      return kExitFailure;
    }
    return std::nullopt;
  }

  int after_a_failure() {
    progress_.finish();
    // The others see the failure on the status topic and end by themselves
    // (the recorder writing what it has); then whatever is left is stopped.
    if (!wait_for_children(children_.all, 5.0)) stop_children(children_.all, 10.0);
    for (ChildProcess* c : children_.all) c->drain(sink());
    const bool interrupted = *failed_->status() == kExitInterrupted;
    fmt::print(stderr, "barsim run: {} {} (exit status {}){}\n", failed_->name(),
               interrupted ? "was interrupted" : "failed", *failed_->status(),
               failed_->last_lines().empty() ? "" : ": " + failed_->last_lines().back());
    return interrupted ? kExitInterrupted : kExitFailure;
  }

  /// The summary completed and judged, the verdict printed, the figures.
  int finish(int status) {
    progress_.finish();
    const double wall = std::chrono::duration<double>(Clock::now() - started_).count();
    if (std::filesystem::exists(o_.out / "summary.json")) {
      nlohmann::json summary = nlohmann::json::parse(std::ifstream(o_.out / "summary.json"));
      if (summary.value("run_id", "") != node_.run_id) {
        fmt::print(stderr, "barsim run: {} holds the summary of run {}, not of this run {}\n", o_.out.string(),
                   summary.value("run_id", "?"), node_.run_id);
        return kExitFailure;
      }
      complete_summary(summary, node_, stability_, children_.owned, children_.middleware_of);
      RunOutcome outcome = outcome_from_json(summary);
      // Every process may have exited 0 and the run still not be whole.
      const bool whole = outcome.status == RunStatus::kCompleted && summary["steps"] == s_.simulation.steps() &&
                         summary["missing_rows"].empty();
      if (status == kExitOk && !whole) {
        fmt::print(stderr, "barsim run: every process exited 0, but the run directory does not hold the whole run\n");
        status = kExitFailure;
      }
      // The verdict printed, summary.json's status and the exit status agree.
      if (status == kExitFailure)
        fail_the_outcome(outcome, summary, o_.out / "events.csv", failure_, failed_, monitor_->plant_step(), s_);
      summary.update(to_json(outcome));
      write_json_file(o_.out / "summary.json", summary);
      if (!o_.quiet || status != kExitOk) {
        fmt::print("barsim run: run {} {} ({} steps, {:.0f} steps/s, {:.3f} s wall); wrote {}\n", node_.run_id,
                   status_text(outcome), summary["steps"].get<std::int64_t>(),
                   summary["steps_per_second"].get<double>(), wall, o_.out.string());
        if (outcome.status == RunStatus::kCompleted) fmt::print("{}", outcome_text(summary));
      }
    } else if (status == kExitOk) {
      fmt::print(stderr, "barsim run: every process finished but {} has no summary.json\n", o_.out.string());
      status = kExitFailure;
    }
    // A run that failed is exported too, when it left a run directory: its file shows how it ended.
    if (o_.mcap && std::filesystem::exists(o_.out / "trajectory.csv") &&
        std::filesystem::exists(o_.out / "scenario.toml")) {
      status = export_after_run(o_.out, "run", o_.quiet, status);
    }
    if (status == kExitOk && !o_.no_plots) status = plot_after_run(o_.out, "run", o_.quiet);
    return status;
  }

  /// Where the children's output goes: above the progress line.
  std::function<void(const std::string&, const std::string&)> sink() {
    return [this](const std::string& name, const std::string& line) {
      if (!o_.quiet) progress_.print(fmt::format("[{}] {}", name, line));
    };
  }

  RunOptions o_;
  const bool run_id_given_;
  const Scenario& s_;
  const StabilityVerdict& stability_;
  dds::ShutdownSignals signals_;  // before any middleware thread exists
  dds::NodeConfig node_;          ///< the node options, resolved once (run())
  std::optional<dds::IdlePoller> idle_poller_;
  std::optional<RunMonitor> monitor_;
  RunChildren children_;
  ProgressLine progress_;
  Clock::time_point started_;
  std::optional<Clock::time_point> running_since_;
  double stall_bound_ = 0.0;
  Clock::time_point last_progress_;
  std::int64_t last_step_ = -2;
  ChildProcess* failed_ = nullptr;
  std::optional<std::string> failure_;  ///< why barsim run itself ended the run (a death, a stall)
};

}  // namespace

int run(const RunOptions& options) {
  dds::NodeConfig node = dds::resolve_node_config(options.node);  // once: nothing after reads the environment
  const bool run_id_given = !node.run_id.empty();
  if (!run_id_given) node.run_id = node.options.run_id = dds::new_run_id();
  const Scenario s = dds::load_node_scenario(node.options);
  const std::optional<StabilityVerdict> stability = stability_gate(s, options.allow_unstable, "run");
  if (!stability) return kExitRefusedUnstable;
  return RunLaunch(options, node, run_id_given, s, *stability).execute();
}

}  // namespace barsim::cli
