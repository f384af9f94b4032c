// barsim-uav-agent SCENARIO --vehicle N [node options]
#include "runtime/command_line.hpp"
#include "runtime/main_support.hpp"
#include "uav_agent/agent_node.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  barsim::dds::NodeOptions options;
  int vehicle = 0;
  barsim::dds::CommandLine command_line(
      "barsim-uav-agent: one vehicle's onboard stack (law, integrator, attitude loop)");
  command_line.node_options(options)
      .option("--vehicle", vehicle, "Vehicle id (1 or 2)", barsim::dds::Check::range(1, 2))
      .required();
  if (const auto status = command_line.parse(argc, argv)) return *status;
  return barsim::dds::run_main("barsim-uav-agent", [&] { barsim::agent::AgentNode(options, signals, vehicle).run(); });
}
