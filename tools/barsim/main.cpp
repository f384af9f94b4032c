// barsim: the umbrella command line (analyze, sim, run, plot).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <functional>

#include "tools/barsim/commands.hpp"

int main(int argc, char** argv) {
  using namespace barsim::cli;
  CLI::App app{"barsim: a bar carried by two different UAVs on cables (Pereira, Roque, Dimarogonas, ICRA 2018)"};
  app.require_subcommand(1);

  AnalyzeOptions analyze_options;
  CLI::App* analyze_cmd = app.add_subcommand("analyze",
                                             "Designed gains, stability conditions and the projected "
                                             "Jacobian against the theory's blocks");
  analyze_cmd->add_option("scenario", analyze_options.scenario, "Scenario file (TOML)")->required();
  analyze_cmd->add_flag("--json", analyze_options.json, "Print one JSON object instead of tables");

  SimOptions sim_options;
  CLI::App* sim_cmd = app.add_subcommand("sim",
                                         "Run the closed loop in one process (no DDS) and write the run "
                                         "directory");
  sim_cmd->add_option("scenario", sim_options.scenario, "Scenario file (TOML)")->required();
  sim_cmd->add_option("--out", sim_options.out, "Run directory to write (created if missing)")->required();
  sim_cmd->add_option("--duration", sim_options.duration, "Override [simulation] duration [s]")
      ->check(CLI::PositiveNumber);
  sim_cmd->add_flag("--allow-unstable", sim_options.allow_unstable,
                    "Run even if the linearised closed loop is not Hurwitz (marked in summary.json)");
  sim_cmd->add_flag("--quiet", sim_options.quiet, "Print nothing but errors");
  sim_cmd->add_flag("--no-plots", sim_options.no_plots, "Do not draw the figures at the end");

  RunOptions run_options;
  CLI::App* run_cmd = app.add_subcommand("run",
                                         "Run plant, agents, supervisor and recorder as separate processes "
                                         "over DDS and write the run directory");
  barsim::dds::add_node_options(*run_cmd, run_options.node);
  run_cmd->add_option("--out", run_options.out, "Run directory to write (created if missing)")->required();
  run_cmd->add_flag("--allow-unstable", run_options.allow_unstable,
                    "Run even if the linearised closed loop is not Hurwitz");
  run_cmd->add_flag("--quiet", run_options.quiet, "Print nothing but errors");
  run_cmd->add_flag("--no-plots", run_options.no_plots, "Do not draw the figures at the end");
  run_cmd
      ->add_option("--external-agent", run_options.external_agent,
                   "Do not start this vehicle's agent: a bridge (docs/bridge.md) takes its place")
      ->check(CLI::Range(1, 2));

  PlotOptions plot_options;
  CLI::App* plot_cmd = app.add_subcommand("plot", "Draw the figures of a run directory (PNG files in it)");
  plot_cmd->add_option("directory", plot_options.directory, "Run directory (from barsim sim or run)")->required();
  plot_cmd->add_flag("--quiet", plot_options.quiet, "Print nothing but errors");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? kExitOk : kExitInvalidInput;
  }
  return barsim::dds::run_main("barsim", std::function<int()>([&] {
                                 if (analyze_cmd->parsed()) return analyze(analyze_options);
                                 if (sim_cmd->parsed()) return sim(sim_options);
                                 if (plot_cmd->parsed()) return plot(plot_options);
                                 return run(run_options);
                               }));
}
