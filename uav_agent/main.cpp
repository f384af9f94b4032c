// barsim-uav-agent SCENARIO --vehicle N [node options]: one vehicle's
// onboard stack (barsim's law, integrator and attitude loop), flown through
// the bridge kit like any bridge.
#include <memory>

#include "barsim/bridge.hpp"
#include "uav_agent/reference_law.hpp"

int main(int argc, char** argv) {
  return barsim::bridge::run_agent(argc, argv, "barsim-uav-agent", [](const barsim::bridge::Vehicle& vehicle) {
    return std::make_unique<barsim::agent::ReferenceLaw>(vehicle);
  });
}
