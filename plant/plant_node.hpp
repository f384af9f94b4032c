// barsim-plant: owns the physical world (core Plant) and sim time.
// Lockstep: publishes the state for step k and, as soon as one command for
// step k from every vehicle and a time grant covering k+1 are in, integrates
// and publishes k+1 (in Cyclone's delivery thread: the per-step hot path).
// Realtime: paces the steps to the wall clock and holds the newest commands.
#pragma once

#include <array>
#include <optional>

#include "core/sim/plant.hpp"
#include "runtime/convert.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"
#include "runtime/trajectory_batcher.hpp"

namespace barsim::plant {

class PlantNode {
 public:
  PlantNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals);
  /// Runs to the last step. Throws on any failure (after publishing it).
  ~PlantNode() { node_.stop_listening(); }
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;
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
  bool answered(std::int64_t k) const;
  bool covered(std::int64_t k) const;
  void wait_for_grant(std::int64_t k, double timeout);
  void wait_for_commands(std::int64_t k);
  /// Lockstep: steps as far as the commands and grants received allow.
  void advance();
  /// Lockstep: waits, with a watchdog on progress, until advance() finished the run.
  void follow_lockstep();
  void run_realtime();
  void wait_for_deadline(std::int64_t k);
  std::string stall_reason(std::int64_t k, double bound) const;
  void publish_state(std::int64_t k);
  void publish_progress(std::int64_t k);
  void publish(const dds::PlantSample& sample);
  /// Writes the closed trajectory batches (the node's own thread, lock released).
  void write_trajectory();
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
  bool lockstep_;
  dds::Node node_;
  const dds::Subscription<barsim_msg_VehicleCommand>* commands_ = nullptr;
  dds::Publication<barsim_msg_SystemState> states_;  ///< per step, for the agents
  dds::TrajectoryBatcher trajectory_;                 ///< the same samples in batches, for recorders
  dds::Publication<barsim_msg_Progress> progress_;
  Plant plant_;
  DisturbanceSchedule disturbances_;
  std::uint32_t disturbances_received_ = 0;
  std::optional<barsim_msg_TimeGrant> grant_;
  std::optional<dds::RunAnnouncement> run_;
  dds::PeerTable peers_;
  std::optional<std::string> duplicate_;
  std::array<Held, 2> held_;
  std::array<dds::HeldCommand, 2> applied_;  ///< held over the previous step
  std::int64_t k_ = 0;                       ///< the step whose state was published last
  std::int64_t progress_reported_ = -1;
  bool stepping_ = false;                    ///< advance() may step (lockstep, after state 0)
  bool finished_ = false;
  std::uint64_t rejected_commands_ = 0;
  std::uint64_t deadline_misses_ = 0;
  dds_time_t wall_start_ = 0;
};

}  // namespace barsim::plant
