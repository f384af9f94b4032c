// The barsim command line: one method declares each subcommand and its
// options, and the one chosen runs under dds::run_main (errors reported
// once, with the exit statuses of runtime/process/main_support.hpp).
#pragma once

#include <functional>
#include <vector>

#include "runtime/process/command_line.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {

class CommandRunner {
 public:
  CommandRunner();
  CommandRunner(const CommandRunner&) = delete;
  CommandRunner& operator=(const CommandRunner&) = delete;

  /// Parses the command line and runs the chosen subcommand; the exit status.
  int main(int argc, char** argv);

 private:
  void add_analyze();
  void add_new();
  void add_sim();
  void add_run();
  void add_security();
  void add_map();
  void add_campaign();
  /// The campaign subcommands that read a campaign directory.
  void add_campaign_directory_commands(dds::CommandLine& campaign_cmd);
  void add_dds_config();
  void add_plot();
  void add_export();
  void add_animate();
  void add_watch();
  /// The subcommand and what it does when chosen.
  void add(dds::CommandLine& command, std::function<int()> body);

  struct Subcommand {
    const dds::CommandLine* command;
    std::function<int()> body;
  };
  dds::CommandLine app_;
  std::vector<Subcommand> subcommands_;
  AnalyzeOptions analyze_options_;
  NewOptions new_options_;
  SimOptions sim_options_;
  RunOptions run_options_;
  SecurityInitOptions security_options_;
  MapOptions map_options_;
  CampaignOptions campaign_options_;
  CampaignSampleOptions campaign_scenario_options_;
  CampaignSampleOptions campaign_replay_options_;
  CampaignRunOptions campaign_run_options_;
  CampaignSlurmOptions campaign_slurm_options_;
  CampaignMergeOptions campaign_merge_options_;
  HostsConfigOptions hosts_config_options_;
  PlotOptions plot_options_;
  ExportOptions export_options_;
  AnimateOptions animate_options_;
  WatchOptions watch_options_;
};

}  // namespace barsim::cli
