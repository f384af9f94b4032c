// barsim-uav-agent SCENARIO --vehicle N [--domain N] [--clock lockstep|realtime] ...
#include <CLI/CLI.hpp>

#include "runtime/main_support.hpp"
#include "uav_agent/agent_node.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  CLI::App app{"barsim-uav-agent: one vehicle's onboard stack (law, integrator, attitude loop)"};
  barsim::dds::NodeOptions options;
  int vehicle = 0;
  barsim::dds::add_node_options(app, options);
  app.add_option("--vehicle", vehicle, "Vehicle id (1 or 2)")->required()->check(CLI::Range(1, 2));
  CLI11_PARSE(app, argc, argv);
  return barsim::dds::run_main("barsim-uav-agent", [&] { barsim::agent::AgentNode(options, signals, vehicle).run(); });
}
