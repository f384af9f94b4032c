// barsim-plant SCENARIO [node options] [--rejoin-timeout S] [--on-vehicle-loss hold|abort] [--recording-buffer N]
#include "plant/plant_node.hpp"
#include "runtime/process/command_line.hpp"
#include "runtime/process/main_support.hpp"

int main(int argc, char** argv) {
  using barsim::dds::Check;
  using LossPolicy = barsim::plant::PlantOptions::LossPolicy;
  barsim::dds::ShutdownSignals signals;
  barsim::dds::NodeOptions options;
  barsim::plant::PlantOptions plant;
  barsim::dds::CommandLine command_line("barsim-plant: integrates the bar, the vehicles and the cables; owns sim time");
  command_line.node_options(options)
      .option("--rejoin-timeout", plant.rejoin_timeout,
              "How long to wait for an agent to rejoin a lost vehicle (lockstep), or for a recorder that is away to "
              "come back",
              Check::positive())
      .unit(barsim::dds::Unit::seconds())
      .option("--recording-buffer", plant.recording_buffer,
              "How many states to keep for a recorder until it confirms them, 256 to 16777216 (about 0.9 kB each)",
              Check::range(256, 1 << 24))
      .choice("--on-vehicle-loss", plant.on_vehicle_loss, {{"hold", LossPolicy::kHold}, {"abort", LossPolicy::kAbort}},
              "Realtime: hold a lost vehicle's last command and accept a rejoining agent, or abort the run");
  if (const auto status = command_line.parse(argc, argv)) return *status;
  return barsim::dds::run_main("barsim-plant", [&] { barsim::plant::PlantNode(options, plant, signals).run(); });
}
