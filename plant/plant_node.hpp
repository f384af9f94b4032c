// barsim-plant: owns the physical world (core Plant) and sim time.
// Lockstep: publishes the state for step k and, as soon as one valid command
// for step k from each vehicle's assigned agent and a time grant covering k+1
// are in, integrates and publishes k+1 (in Cyclone's delivery thread: the
// per-step hot path). Realtime: paces the steps to the wall clock and holds
// the newest commands. Faults (docs/reliability.md): rejected commands,
// refused and lost agents, a lost supervisor, physical faults.
#pragma once

#include <array>
#include <map>
#include <optional>

#include "core/sim/physics_check.hpp"
#include "core/sim/plant.hpp"
#include "runtime/convert.hpp"
#include "runtime/event_ledger.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"
#include "runtime/trajectory_batcher.hpp"

namespace barsim::plant {

struct PlantOptions {
  /// Lockstep: how long to wait for an agent to rejoin a lost vehicle [s].
  double rejoin_timeout = 60.0;
  /// Realtime: on losing a vehicle's agent, hold its last command (and accept a
  /// rejoining agent) or abort the run.
  enum class LossPolicy { kHold, kAbort } on_vehicle_loss = LossPolicy::kHold;
  /// A command whose thrust exceeds this times the vehicle's and the bar's
  /// weight is implausible and rejected.
  double max_thrust_factor = 10.0;
};

/// The run stopped on a physical fault.
class PhysicsStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PlantNode {
 public:
  PlantNode(const dds::NodeOptions& options, const PlantOptions& plant_options, dds::ShutdownSignals& signals);
  ~PlantNode() { node_.stop_listening(); }
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;
  /// Runs to the last step. Throws on any failure (after publishing it).
  void run();

 private:
  struct Owner {
    std::uint32_t incarnation = 0;
    std::string origin;
  };
  /// What the plant knows of one vehicle.
  struct Vehicle {
    std::optional<Owner> owner;         ///< the agent assigned to it
    dds::CommandSample command;         ///< the newest valid command
    dds_time_t received = 0;            ///< its source timestamp [ns]
    bool valid = false;                 ///< a command was received
    bool lost = false;                  ///< its agent died; waiting for another (lockstep) or holding (realtime)
    bool rejoining = false;             ///< a new agent took over; state k is re-sent until it answers
    std::int64_t lost_at_step = 0;
    std::uint32_t refused = 0;          ///< incarnation last refused (reported once)
  };

  void on_command(const barsim_msg_VehicleCommand& m, const dds_sample_info_t& info);
  void reject(const std::string& reason);
  void on_disturbance(const barsim_msg_Disturbance& m);
  void on_status(const barsim_msg_Status& m, const dds_sample_info_t& info);
  void assign(size_t j, const Owner& owner);
  void vehicle_lost(size_t j);
  void incident(int kind, size_t j, double latency, const std::string& message);
  void start();
  bool answered(std::int64_t k) const;
  bool covered(std::int64_t k) const;
  bool streams_matched() const;
  void wait_for_grant(std::int64_t k, double timeout);
  void wait_for_commands(std::int64_t k);
  /// Lockstep: steps as far as the commands and grants received allow.
  void advance();
  /// Lockstep: waits, with watchdogs on progress and on lost vehicles, until advance() finished the run.
  void follow_lockstep();
  void watch_lost_vehicles(dds::Watchdog& rejoin);
  void run_realtime();
  void wait_for_deadline(std::int64_t k);
  std::string stall_reason(std::int64_t k, double bound) const;
  void publish_state(std::int64_t k);
  void publish_progress(std::int64_t k);
  /// The plant's current state as step k's sample.
  dds::PlantSample sample(std::int64_t k, const std::array<dds::HeldCommand, 2>& held, std::uint32_t flags) const;
  void publish(const dds::PlantSample& sample);
  /// Writes the closed trajectory batches (the node's own thread, lock released).
  void write_trajectory();
  /// The newest commands, as held from now on.
  std::array<dds::HeldCommand, 2> hold() const;
  void integrate(std::int64_t k);
  /// After the final state: the answers to it, for the recorder.
  void publish_epilogue();
  std::string missing_vehicles() const;
  std::string lost_vehicles() const;
  void fail_if_peer_failed() const;
  /// Hands the recorder every state published, then says why the run ended.
  void finish(int phase, const std::string& message);

  dds::NodeOptions options_;
  PlantOptions plant_options_;
  Scenario scenario_;
  double h_;
  std::int64_t last_step_;
  bool lockstep_;
  dds::Node node_;
  const dds::Subscription<barsim_msg_VehicleCommand>* commands_ = nullptr;
  dds::Publication<barsim_msg_SystemState> states_;  ///< per step, for the agents
  dds::TrajectoryBatcher trajectory_;                 ///< the same samples in batches, for recorders
  dds::Publication<barsim_msg_Progress> progress_;
  dds::Publication<barsim_msg_Assignment> assignments_;
  dds::Publication<barsim_msg_Incident> incidents_;
  Plant plant_;
  DisturbanceSchedule disturbances_;
  dds::EventLedger disturbance_numbers_;  ///< the disturbances admitted, by number
  std::uint32_t rejected_disturbances_ = 0;
  std::optional<barsim_msg_TimeGrant> grant_;
  std::optional<dds::RunAnnouncement> run_;
  dds::PeerTable peers_;
  std::array<Vehicle, 2> vehicles_;
  std::array<dds::HeldCommand, 2> applied_;  ///< held over the previous step
  barsim_msg_SystemState last_state_{};      ///< re-sent to a rejoining agent
  std::int64_t k_ = 0;                       ///< the step whose state was published last
  std::int64_t progress_reported_ = -1;
  bool stepping_ = false;                    ///< advance() may step (lockstep, after state 0)
  bool finished_ = false;
  bool state_published_ = false;
  bool epilogue_published_ = false;
  std::optional<PhysicsFault> fault_;
  std::uint32_t rejected_commands_ = 0;
  std::map<std::string, std::uint32_t> rejection_reasons_;
  std::uint64_t deadline_misses_ = 0;
  dds_time_t wall_start_ = 0;
};

}  // namespace barsim::plant
