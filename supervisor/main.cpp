// barsim-supervisor SCENARIO [--domain N] [--clock lockstep|realtime] [--horizon S] [--no-recorder] ...
#include <CLI/CLI.hpp>

#include "runtime/main_support.hpp"
#include "supervisor/supervisor_node.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  CLI::App app{"barsim-supervisor: issues setpoints and disturbances, grants time, ends the run"};
  barsim::dds::NodeOptions options;
  barsim::supervisor::SupervisorOptions supervisor;
  barsim::dds::add_node_options(app, options);
  app.add_option("--horizon", supervisor.horizon, "Sim time granted ahead of the plant [s]")
      ->check(CLI::PositiveNumber);
  bool no_recorder = false;
  app.add_flag("--no-recorder", no_recorder, "Run without a recorder (nothing is written)");
  CLI11_PARSE(app, argc, argv);
  supervisor.recorder = !no_recorder;
  return barsim::dds::run_main("barsim-supervisor",
                               [&] { barsim::supervisor::SupervisorNode(options, supervisor, signals).run(); });
}
