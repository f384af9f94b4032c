// barsim-plant SCENARIO [--domain N] [--clock lockstep|realtime] ...
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "plant/plant_node.hpp"
#include "runtime/main_support.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  CLI::App app{"barsim-plant: integrates the bar, the vehicles and the cables; owns sim time"};
  barsim::dds::NodeOptions options;
  barsim::dds::add_node_options(app, options);
  CLI11_PARSE(app, argc, argv);
  return barsim::dds::run_main("barsim-plant", [&] { barsim::plant::PlantNode(options, signals).run(); });
}
