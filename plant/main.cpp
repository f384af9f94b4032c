// barsim-plant SCENARIO [--domain N] [--clock lockstep|realtime] [--rejoin-timeout S] [--on-vehicle-loss hold|abort]
// ...
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "plant/plant_node.hpp"
#include "runtime/main_support.hpp"

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  CLI::App app{"barsim-plant: integrates the bar, the vehicles and the cables; owns sim time"};
  barsim::dds::NodeOptions options;
  barsim::plant::PlantOptions plant;
  barsim::dds::add_node_options(app, options);
  app.add_option("--rejoin-timeout", plant.rejoin_timeout,
                 "How long to wait for an agent to rejoin a lost vehicle (lockstep), or for a recorder that is "
                 "away to come back [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--recording-buffer", plant.recording_buffer,
                 "States kept for a recorder until it confirms them (about 0.5 kB each)")
      ->check(CLI::Range(std::size_t{256}, std::size_t{1} << 24));
  const std::map<std::string, barsim::plant::PlantOptions::LossPolicy> policies{
      {"hold", barsim::plant::PlantOptions::LossPolicy::kHold},
      {"abort", barsim::plant::PlantOptions::LossPolicy::kAbort}};
  app.add_option("--on-vehicle-loss", plant.on_vehicle_loss,
                 "Realtime: hold a lost vehicle's last command (default) or abort")
      ->transform(CLI::CheckedTransformer(policies, CLI::ignore_case));
  CLI11_PARSE(app, argc, argv);
  return barsim::dds::run_main("barsim-plant", [&] { barsim::plant::PlantNode(options, plant, signals).run(); });
}
