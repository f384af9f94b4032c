// The barsim subcommands. Each returns the process exit status; errors are
// thrown and reported by main.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "runtime/process/main_support.hpp"
#include "runtime/process/node.hpp"

namespace barsim::cli {

using dds::kExitFailure;
using dds::kExitInterrupted;
using dds::kExitInvalidInput;
using dds::kExitOk;
using dds::kExitRefusedUnstable;

struct AnalyzeOptions {
  std::filesystem::path scenario;
  bool json = false;
  std::optional<int> setpoint;         ///< narrows the verdict to this setpoint of the timeline, 1..N
  std::optional<double> pitch_deg;     ///< overrides that setpoint's pitch [deg]
  std::optional<double> normal_force;  ///< overrides its normal force [N]
};
int analyze(const AnalyzeOptions& options);

struct NewOptions {
  std::filesystem::path file;  ///< the scenario file to write
  std::string from = "new";    ///< the shipped scenario to copy (scenarios/NAME.toml)
  bool force = false;          ///< replace an existing file
  bool list = false;           ///< print the shipped names instead
  bool quiet = false;
};
/// barsim new: a scenario to start from, a copy of a shipped one (docs/scenario.md, "Starting a scenario").
int new_scenario(const NewOptions& options);

struct SimOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;
  std::optional<double> duration;     ///< overrides [simulation] duration [s]
  std::optional<std::uint64_t> seed;  ///< overrides [scenario] seed
  bool allow_unstable = false;
  bool quiet = false;
  bool no_plots = false;
  bool mcap = false;  ///< also OUT/run.mcap at the end (docs/tools.md)
};
int sim(const SimOptions& options);

struct RunOptions {
  dds::NodeOptions node;  ///< scenario, domain, DDS config, clock, timeouts, duration
  std::filesystem::path out;
  bool allow_unstable = false;
  bool quiet = false;
  bool no_plots = false;
  std::optional<int> external_agent;  ///< this vehicle's agent is a bridge started by the user
  /// --dds-for ROLE=IMPL: a child on another middleware than --dds (roles
  /// plant, agent1, agent2, supervisor, recorder).
  std::vector<std::string> middleware_for;
  /// --secure: DDS Security, with the identities of --security if given,
  /// else with new ones made in OUT/security for this run.
  bool secure = false;
  /// --rt: the plant and the agents at SCHED_FIFO kRtPriority (unless
  /// --rt-priority gives another), and the CPUs polled while idle.
  bool rt = false;
  /// --poll-idle: every CPU kept busy at SCHED_IDLE while the run lasts (dds::IdlePoller).
  bool poll_idle = false;
  bool mcap = false;  ///< also OUT/run.mcap at the end (docs/tools.md)
};
inline constexpr int kRtPriority = 80;
int run(const RunOptions& options);

struct MapOptions {
  std::filesystem::path scenario;
  std::string x;  ///< KEY=LO:HI:N
  std::string y;
  std::filesystem::path out;
  int setpoint = 1;  ///< the setpoint whose equilibrium is analysed
  std::string metric = "max_real_part";
  std::vector<std::string> marks;  ///< X,Y[,LABEL]: points to mark on map.png besides the scenario's own
  int jobs = 0;                    ///< threads; 0: one per core
  bool quiet = false;
  bool no_plots = false;
};
/// A stability map over two of the scenario's numbers (map.csv, map.json, map.png).
int map(const MapOptions& options);

struct CampaignOptions {
  std::filesystem::path file;  ///< the campaign file; empty when a campaign subcommand was chosen
  std::filesystem::path out;
  int jobs = 0;                 ///< threads; 0: one per core
  bool resume = false;          ///< keep DIR's finished parts, compute the rest
  std::string dask;             ///< the scheduler's address; empty: on this machine
  std::int64_t chunk_size = 0;  ///< samples per part; 0: chosen from the samples and jobs
  bool quiet = false;
  bool no_plots = false;
};
/// barsim campaign FILE --out DIR: a Monte Carlo campaign (docs/campaigns.md).
int campaign(const CampaignOptions& options);

struct CampaignSampleOptions {
  std::filesystem::path directory;  ///< a campaign directory
  std::int64_t sample = 0;          ///< K, counted from 0
  std::filesystem::path out;        ///< replay's run directory
  bool quiet = false;
  bool no_plots = false;
};
/// barsim campaign scenario DIR K: sample K's scenario file on standard output.
int campaign_scenario(const CampaignSampleOptions& options);
/// barsim campaign replay DIR K --out RUN: sample K flown as barsim sim flies it.
int campaign_replay(const CampaignSampleOptions& options);

struct CampaignRunOptions {
  std::filesystem::path directory;
  std::string samples;  ///< A:B
  std::string chunk;    ///< I/N
  bool to_stdout = false;
  int jobs = 1;
};
/// barsim campaign run DIR (--samples A:B | --chunk I/N): one part of a campaign.
int campaign_run(const CampaignRunOptions& options);

struct CampaignSlurmOptions {
  std::filesystem::path directory;
  std::filesystem::path from;  ///< a campaign file to prepare the directory from first; empty: DIR is prepared
  int tasks = 0;               ///< 0: one per 100 samples
};
/// barsim campaign slurm DIR: DIR/slurm.sh, a Slurm job array of campaign run tasks.
int campaign_slurm(const CampaignSlurmOptions& options);

struct CampaignMergeOptions {
  std::filesystem::path directory;
  bool quiet = false;
  bool no_plots = false;
};
/// barsim campaign merge DIR: campaign.csv, summary.json and the figures from DIR/parts.
int campaign_merge(const CampaignMergeOptions& options);

struct SecurityInitOptions {
  std::filesystem::path directory;
  int days = 365;             ///< validity of the certificates and permissions
  std::optional<int> domain;  ///< the one domain they allow; empty: 0 to 230
  bool force = false;
  bool quiet = false;
};
/// DDS Security identities, governance and permissions for every role (docs/security.md).
int security_init(const SecurityInitOptions& options);
/// What security_init writes, into dir (created), valid for days, for the domain (empty: 0 to 230).
void make_security_directory(const std::filesystem::path& dir, int days, std::optional<int> domain);

struct HostsConfigOptions {
  dds::Middleware middleware = dds::Middleware::kCyclone;
  dds::HostConfig host;
  std::filesystem::path out;  ///< empty: standard output
};
/// barsim dds-config: the middleware configuration of one host of a run across hosts (docs/deployment.md).
int hosts_config(const HostsConfigOptions& options);

struct PlotOptions {
  std::filesystem::path directory;
  bool quiet = false;
};
/// The figures of a run directory (tools/plot/barsim_plot.py, run as barsim-plot).
int plot(const PlotOptions& options);
/// After a successful run: the figures, or kExitFailure saying that plotting failed.
int plot_after_run(const std::filesystem::path& directory, const std::string& command, bool quiet);

struct ExportOptions {
  std::filesystem::path directory;
  bool mcap = false;          ///< the format; the only one, and required
  std::filesystem::path out;  ///< empty: DIR/run.mcap
  bool quiet = false;
};
/// barsim export DIR --mcap: the run as an MCAP file for Foxglove, PlotJuggler and rosbag2 (docs/tools.md).
int export_run(const ExportOptions& options);
/// After barsim sim or run, with --mcap: DIR/run.mcap of whatever the run
/// directory holds (a failed or interrupted run too, to look into it).
/// The run's exit status, or kExitFailure when a run that succeeded could
/// not be exported.
int export_after_run(const std::filesystem::path& directory, const std::string& command, bool quiet, int status);

struct AnimateOptions {
  std::filesystem::path directory;
  std::string view = "iso";    ///< iso, top or side
  bool gif = false;            ///< also animation.gif
  double speed = 1.0;          ///< seconds of the run per second of video
  std::optional<double> from;  ///< [s]; empty: the first row
  std::optional<double> to;    ///< [s]; empty: the last row
  int fps = 30;
  std::string size = "1280x720";
  bool quiet = false;
};
/// A video of a run directory, DIR/animation.mp4 (tools/plot/barsim_animate.py, run as barsim-animate).
int animate(const AnimateOptions& options);

struct WatchOptions {
  std::filesystem::path directory;
  std::string view = "iso";
  int fps = 25;         ///< redraws per second at most
  double wait = 60.0;   ///< [s] for the run to start
  double stall = 30.0;  ///< [s] without a new row: the run stopped
  bool hold = false;    ///< keep the window after the run ended
};
/// A live window following a run directory being written (tools/plot/barsim_watch.py, run as barsim-watch).
int watch(const WatchOptions& options);

}  // namespace barsim::cli
