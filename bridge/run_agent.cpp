// run_agent(): barsim-uav-agent's command line, the signals, and the exit
// statuses of every barsim program, around the kit's agent.
#include <fmt/format.h>

#include "barsim/bridge.hpp"
#include "bridge/agent_node.hpp"
#include "runtime/process/command_line.hpp"
#include "runtime/process/main_support.hpp"

namespace barsim::bridge {

int run_agent(int argc, char** argv, const std::string& program, const LawFactory& make_law) {
  dds::ShutdownSignals signals;  // before any middleware thread exists
  dds::NodeOptions options;
  int vehicle = 0;
  dds::CommandLine command_line(fmt::format("{}: flies one vehicle of a barsim run", program));
  command_line.node_options(options)
      .option("--vehicle", vehicle, "The vehicle to fly, 1 or 2", dds::Check::range(1, 2))
      .required();
  if (const auto status = command_line.parse(argc, argv)) return *status;
  return dds::run_main(program, [&] { AgentNode(options, signals, vehicle, make_law).run(); });
}

}  // namespace barsim::bridge
