// barsim-supervisor SCENARIO [node options] [--horizon S] [--no-recorder]
#include "runtime/process/command_line.hpp"
#include "runtime/process/main_support.hpp"
#include "supervisor/supervisor_node.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  barsim::dds::NodeOptions options;
  barsim::supervisor::SupervisorOptions supervisor;
  bool no_recorder = false;
  barsim::dds::CommandLine command_line(
      "barsim-supervisor: issues setpoints and disturbances, grants time, ends the run");
  command_line.node_options(options)
      .option("--horizon", supervisor.horizon, "How far ahead of the plant to grant simulated time",
              barsim::dds::Check::positive())
      .unit(barsim::dds::Unit::seconds())
      .flag("--no-recorder", no_recorder, "Run without a recorder (nothing is written)");
  if (const auto status = command_line.parse(argc, argv)) return *status;
  supervisor.recorder = !no_recorder;
  return barsim::dds::run_main("barsim-supervisor",
                               [&] { barsim::supervisor::SupervisorNode(options, supervisor, signals).run(); });
}
