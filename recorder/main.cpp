// barsim-recorder SCENARIO --out DIR [--domain N] [--clock lockstep|realtime] ...
#include <CLI/CLI.hpp>

#include "recorder/recorder_node.hpp"
#include "runtime/main_support.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  CLI::App app{"barsim-recorder: writes the run directory from the topics"};
  barsim::dds::NodeOptions options;
  std::filesystem::path out;
  barsim::dds::add_node_options(app, options);
  app.add_option("--out", out, "Run directory to write")->required();
  CLI11_PARSE(app, argc, argv);
  return barsim::dds::run_main("barsim-recorder", [&] { barsim::recorder::RecorderNode(options, signals, out).run(); });
}
