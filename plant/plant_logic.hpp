// The plant's protocol without middleware, in the manner of a Drake
// LeafSystem: what comes in (commands, grants, disturbances, the recorder's
// confirmations, the others' status) goes to a handler, what goes out
// (states, progress, assignments, incidents, reports, status) goes through
// a PlantTransport, and where the run is lives in one PlantStage.
//
// Lockstep (docs/runtime.md, "Time"): state k is published; as soon as one
// valid command for step k from each vehicle's assigned agent and a time
// grant covering k+1 are in (and the recorder is not too far behind),
// advance() integrates and publishes k+1. Realtime: the node paces the steps
// to the wall clock and step_realtime() integrates with the newest commands.
// Faults (docs/reliability.md): rejected commands and events, refused, lost
// and rejoining agents, a recorder that is away, a lost supervisor, physical
// faults. Every wait is the node's (plant_node.hpp): the logic says what it
// waits for (answered(), covered(), agents_ended(), stall_reason()).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "core/scenario/scenario.hpp"
#include "core/sim/physics_check.hpp"
#include "core/sim/plant.hpp"
#include "plant/plant_stage.hpp"
#include "plant/plant_transport.hpp"
#include "plant/recorder_watch.hpp"
#include "runtime/protocol/command_admission.hpp"
#include "runtime/protocol/event_ledger.hpp"
#include "runtime/protocol/latency_histogram.hpp"
#include "runtime/protocol/lockstep_gate.hpp"
#include "runtime/protocol/vehicle_roster.hpp"

namespace barsim::plant {

struct PlantOptions {
  /// How long to wait for an agent to rejoin a lost vehicle (lockstep), and
  /// for a recorder that is away to come back [s].
  double rejoin_timeout = 60.0;
  /// Realtime: on losing a vehicle's agent, hold its last command (and accept a
  /// rejoining agent) or abort the run.
  enum class LossPolicy { kHold, kAbort } on_vehicle_loss = LossPolicy::kHold;
  /// A command whose thrust exceeds this times the vehicle's and the bar's
  /// weight is implausible and rejected.
  double max_thrust_factor = 10.0;
  /// States kept for a recorder that has not confirmed them yet (about 0.9 kB
  /// each). Lockstep never runs more than half of them ahead of the recorder.
  std::size_t recording_buffer = 16384;
};

/// The plant's options and the node options its logic uses.
struct PlantConfig {
  PlantOptions plant;
  dds::ClockMode clock = dds::ClockMode::kLockstep;
  double step_timeout = 10.0;     ///< [s] wall clock, for one step's answer
  double liveliness_lease = 1.0;  ///< [s]
};

class PlantLogic {
 public:
  using Buffer = RecorderWatch::Buffer;

  /// recording: the states kept for the recorder (its capacity is --recording-buffer).
  PlantLogic(const Scenario& scenario, const PlantConfig& config, Buffer& recording, PlantTransport& transport);
  PlantLogic(const PlantLogic&) = delete;
  PlantLogic& operator=(const PlantLogic&) = delete;

  // What comes in.
  /// A command that came on vehicle topic_vehicle's topic: admitted or rejected (docs/reliability.md).
  void on_command(const dds::CommandSample& c, const dds::SampleInfo& info, int topic_vehicle);
  void on_grant(const dds::TimeGrant& grant) { gate_.set_grant(grant); }
  void on_disturbance(const DisturbanceEvent& e);
  void on_recorded(const dds::Recorded& m);
  /// An agent's status (the others' are the transport's peers): who flies which vehicle.
  void on_status(const dds::StatusMessage& m, const dds::SampleInfo& info);
  /// After the listeners' data: lockstep steps as far as it now may; otherwise the node's thread wakes.
  void react();

  // Start-up.
  /// What the run waits for before it starts ("vehicle 2, the supervisor's run info"); empty: nothing.
  std::string waiting_to_start(bool have_run_info) const;
  /// The run info said whether a recorder takes part.
  void join(bool recording);
  /// Publishes state 0 and starts stepping (lockstep: as far as the data allows).
  void start_stepping();

  // Lockstep.
  /// Steps as far as the commands, grants and the recorder allow.
  void advance();
  /// Between two pumps of the follow loop: fails what the run must not
  /// survive (a peer's failure, a needed disturbance refused, the lost
  /// supervisor, a vehicle or recorder away past --rejoin-timeout), watches
  /// the recorder, re-sends the state to a rejoining agent and publishes
  /// PAUSED or RUNNING when that changed.
  void lockstep_turn();
  /// Paused (the last PAUSED or RUNNING published was PAUSED).
  bool paused() const { return !paused_.empty(); }

  // Realtime.
  /// Fails a run at step k whose peer failed or whose supervisor is lost.
  void fail_if_the_run_cannot_go_on(std::int64_t k) const;
  /// Fails on a needed disturbance refused; watches the recorder.
  void watch_realtime();
  /// Step k's deadline came, `lateness` seconds late: counts the misses and
  /// fails on a vehicle whose newest command is older than the step timeout.
  void deadline_reached(std::int64_t k, double lateness);
  /// Integrates the step with the commands held and publishes the next state (not after a fault).
  void step_realtime();
  /// After the last state's deadline: the epilogue.
  void finish_realtime();

  // What the node waits for.
  bool answered(std::int64_t k) const { return dds::LockstepGate::answered(k, answers()); }
  bool covered(std::int64_t k) const { return gate_.covered(k); }
  /// Why state k+1 has not come after `bound` seconds.
  std::string stall_reason(std::int64_t k, double bound) const { return gate_.stall_reason(k, answers(), bound); }
  void fail_if_peer_failed() const { transport_.peers().throw_if_ended("plant"); }
  /// Every vehicle's agent reported the end of its part. Throws when one was
  /// lost after the last step (lockstep, or realtime with --on-vehicle-loss abort).
  bool agents_ended() const;
  /// Which agent did not report the end of its part within bound seconds.
  std::string agent_not_ended(double bound) const;

  // The end.
  /// Publishes the epilogue if the last state's answers are in (not after a
  /// fault) and closes the recording; once: false if it was closed already.
  bool close_the_recording();
  bool recording() const { return recorder_.recording(); }
  RecorderWatch& recorder() { return recorder_; }
  const RecorderWatch& recorder() const { return recorder_; }
  /// The recorder confirmed every row published.
  bool recording_confirmed() const { return recording_.acknowledged() >= rows_closed_; }
  /// After the hand-over: why the recording is not complete, if it is not.
  std::optional<std::string> recording_problem() const { return recorder_.incomplete(rows_closed_); }
  /// Publishes PAUSED (what the run waits for) or RUNNING when that changed
  /// from `said`, which it updates; true if it did.
  bool say_whether_paused(std::string& said);
  /// The DONE status's message.
  std::string done_report(double wall_seconds) const;

  PlantStage stage() const { return stage_; }
  /// The step whose state was published last.
  std::int64_t step() const { return k_; }
  std::int64_t last_step() const { return last_step_; }
  bool lockstep() const { return lockstep_; }
  const std::optional<PhysicsFault>& fault() const { return fault_; }
  const dds::VehicleRoster& roster() const { return roster_; }

 private:
  /// The commands the plant has of one vehicle (who flies it is in roster_).
  struct Vehicle {
    dds::CommandSample command;         ///< the newest valid command
    std::int64_t received = 0;          ///< its source timestamp [ns since the epoch]
    bool valid = false;                 ///< a command was received from the current agent
    bool rejoining = false;             ///< a new agent took over; state k is re-sent until it answers
    std::int64_t rejoined_at_step = 0;  ///< ... the k: it has rejoined once it answers a later state
    std::int64_t lost_at_step = 0;
    std::string last_agent;  ///< the lost agent's pid@host
  };
  static double seconds_between(std::int64_t from_ns, std::int64_t to_ns) {
    return static_cast<double>(to_ns - from_ns) * 1e-9;
  }
  Vehicle& vehicle(int id) { return vehicles_[static_cast<size_t>(id - 1)]; }
  const Vehicle& vehicle(int id) const { return vehicles_[static_cast<size_t>(id - 1)]; }

  void reject(const std::string& reason);
  void apply(const std::vector<dds::VehicleRoster::Event>& events);
  void vehicle_lost(int id, const dds::VehicleRoster::Agent& agent);
  void incident(dds::IncidentKind kind, int vehicle, double latency, const std::string& message);
  /// What each vehicle's assigned agent answered last (for the lockstep gate).
  dds::LockstepGate::Answers answers() const;
  bool after_the_last_step() const { return stage_ == PlantStage::kFinished || stage_ == PlantStage::kHandedOver; }
  std::string missing_vehicles() const;
  /// Throws once the run waits for a disturbance this plant refused.
  void fail_if_a_needed_disturbance_was_refused();
  /// Lockstep: fails a vehicle or the recorder away past --rejoin-timeout; re-sends the state to a rejoining agent.
  void watch_lost_vehicles();
  /// Lockstep: the run is held at the recording window (the recorder is alive but behind).
  bool held_at_the_window() const;
  /// What the lockstep run waits for while paused ("vehicle 2 (no agent), the recorder"); empty when not paused.
  std::string paused_for() const;
  void publish_state(std::int64_t k);
  void publish_progress(std::int64_t k);
  /// The plant's current state as step k's sample.
  dds::PlantSample sample(std::int64_t k, const std::array<dds::HeldCommand, kVehicles>& held,
                          std::uint32_t flags) const;
  void publish(const dds::PlantSample& sample);
  /// The newest commands, as held from now on.
  std::array<dds::HeldCommand, kVehicles> hold() const;
  void integrate(std::int64_t k);
  /// After the final state: the answers to it, for the recorder.
  void publish_epilogue();

  Scenario scenario_;
  PlantOptions options_;
  double step_timeout_;
  double h_;
  std::int64_t last_step_;
  bool lockstep_;
  Buffer& recording_;
  PlantTransport& transport_;
  dds::CommandAdmission admission_;
  Plant plant_;
  DisturbanceSchedule disturbances_;
  dds::EventIntake<DisturbanceEvent> disturbance_intake_;  ///< the disturbances admitted, by number
  std::uint32_t rejected_disturbances_ = 0;
  dds::NeededRefusal needed_refusal_;  ///< a disturbance the run needs was refused
  dds::LockstepGate gate_;             ///< lockstep: when state k+1 may come, and why not
  dds::VehicleRoster roster_;
  std::set<std::uint32_t> agents_ended_;  ///< the agents (incarnations) that reported a final status
  std::array<Vehicle, kVehicles> vehicles_;
  RecorderWatch recorder_;
  PlantStage stage_ = PlantStage::kStartingUp;
  std::int64_t rows_closed_ = 0;  ///< rows 0 .. rows_closed_-1 can be recorded from what was published
  std::array<dds::HeldCommand, kVehicles> applied_;  ///< held over the previous step
  dds::PlantSample last_state_;                      ///< re-sent to a rejoining agent
  std::int64_t k_ = 0;                               ///< the step whose state was published last
  std::int64_t progress_reported_ = -1;
  std::optional<PhysicsFault> fault_;
  std::uint32_t rejected_commands_ = 0;
  std::map<std::string, std::uint32_t> rejection_reasons_;
  std::uint64_t deadline_misses_ = 0;
  double lateness_ = 0.0;                ///< realtime: how late the last step began after its deadline [s]
  dds::LatencyHistogram step_lateness_;  ///< realtime: every step's lateness
  std::string paused_;                   ///< lockstep: what the run waits for, as last published; empty while it runs
  /// Lockstep: when a vehicle or the recorder away has waited out --rejoin-timeout.
  PlantTransport::Clock::time_point rejoin_deadline_{};
};

}  // namespace barsim::plant
