// barsim-recorder SCENARIO --out DIR [node options]
#include "recorder/recorder_node.hpp"
#include "runtime/process/command_line.hpp"
#include "runtime/process/main_support.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  barsim::dds::NodeOptions options;
  std::filesystem::path out;
  barsim::dds::CommandLine command_line("barsim-recorder: writes the run directory from the topics");
  command_line.node_options(options).run_directory(out);
  if (const auto status = command_line.parse(argc, argv)) return *status;
  return barsim::dds::run_main("barsim-recorder", [&] { barsim::recorder::RecorderNode(options, signals, out).run(); });
}
