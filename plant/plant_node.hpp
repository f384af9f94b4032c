// barsim-plant: owns the physical world (core Plant) and sim time. Publishes
// the state for step k, waits for one command for step k from every vehicle
// and for a time grant covering k+1 (lockstep), or paces to the wall clock
// and holds the latest commands (realtime), then integrates.
#pragma once

#include <array>
#include <optional>

#include "core/sim/plant.hpp"
#include "runtime/convert.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"

namespace barsim::plant {

class PlantNode {
 public:
  PlantNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals);
  /// Runs to the last step. Throws on any failure (after publishing it).
  void run();

 private:
  /// The newest command received from one vehicle.
  struct Held {
    dds::CommandSample sample;
    dds_time_t received = 0;  ///< source timestamp [ns]
    bool valid = false;
  };

  void on_command(const barsim_msg_VehicleCommand& m, const dds_sample_info_t& info);
  void on_status(const barsim_msg_Status& m, const dds_sample_info_t& info);
  void start();
  void wait_for_grant(std::int64_t k, double timeout);
  void publish_state(std::int64_t k);
  void wait_for_commands(std::int64_t k);
  void wait_for_deadline(std::int64_t k);
  /// The newest commands, as held from now on.
  std::array<dds::HeldCommand, 2> hold() const;
  void integrate(std::int64_t k);
  /// After the final state: the answers to it, for the recorder.
  void publish_epilogue();
  std::string missing_vehicles() const;
  void fail_if_peer_failed() const;

  dds::NodeOptions options_;
  Scenario scenario_;
  double h_;
  std::int64_t last_step_;
  dds::Node node_;
  dds::Subscription<barsim_msg_VehicleCommand> commands_;
  dds::Subscription<barsim_msg_TimeGrant> grants_;
  dds::Subscription<barsim_msg_Disturbance> disturbance_events_;
  dds::Subscription<barsim_msg_Status> statuses_;
  dds::Subscription<barsim_msg_RunInfo> runs_;
  dds::Publication<barsim_msg_SystemState> states_;
  Plant plant_;
  DisturbanceSchedule disturbances_;
  std::uint32_t disturbances_received_ = 0;
  std::optional<barsim_msg_TimeGrant> grant_;
  std::optional<dds::RunAnnouncement> run_;
  dds::PeerTable peers_;
  std::optional<std::string> duplicate_;
  std::array<Held, 2> held_;
  std::array<dds::HeldCommand, 2> applied_;  ///< held over the previous step
  std::uint64_t rejected_commands_ = 0;
  std::uint64_t deadline_misses_ = 0;
  dds_time_t wall_start_ = 0;
};

}  // namespace barsim::plant
