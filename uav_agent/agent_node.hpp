// barsim-uav-agent --vehicle N: one vehicle's onboard stack. For each state
// it computes the vehicle's command with its own law, integrator and
// attitude loop (core VehicleController) and publishes the thrust vector.
#pragma once

#include <optional>

#include "core/control/vehicle_controller.hpp"
#include "runtime/convert.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"

namespace barsim::agent {

class AgentNode {
 public:
  /// vehicle is 1 or 2.
  AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle);
  void run();

 private:
  void start();
  /// Waits for the next state to answer; false when the run is over.
  bool next_state();
  void wait_for_setpoints(std::int64_t k);
  void answer(const dds::PlantSample& state);
  void fail_if_plant_gone() const;

  dds::NodeOptions options_;
  Scenario scenario_;
  int vehicle_;
  int index_;
  double h_;
  dds::Node node_;
  dds::Subscription<barsim_msg_SystemState> states_;
  dds::Subscription<barsim_msg_Setpoint> setpoint_events_;
  dds::Subscription<barsim_msg_TimeGrant> grants_;
  dds::Subscription<barsim_msg_Status> statuses_;
  dds::Subscription<barsim_msg_RunInfo> runs_;
  dds::Publication<barsim_msg_VehicleCommand> commands_;
  dds::Publication<barsim_msg_VehicleDescription> descriptions_;
  VehicleController controller_;
  SetpointSchedule setpoints_;
  std::uint32_t setpoints_received_ = 0;
  std::optional<barsim_msg_TimeGrant> grant_;
  std::optional<dds::RunAnnouncement> run_;
  dds::PeerTable peers_;
  std::vector<dds::PlantSample> pending_;  ///< states received, oldest first
  std::int64_t answered_ = -1;
  std::uint64_t skipped_states_ = 0;
  bool final_answered_ = false;
};

}  // namespace barsim::agent
