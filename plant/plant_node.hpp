// barsim-plant: owns the physical world (core Plant) and sim time.
// Lockstep: publishes the state for step k and, as soon as one valid command
// for step k from each vehicle's assigned agent and a time grant covering k+1
// are in (and the recorder is not too far behind), integrates and publishes
// k+1 (in Cyclone's delivery thread: the per-step hot path). Realtime: paces
// the steps to the wall clock and holds the newest commands. Faults
// (docs/reliability.md): rejected commands and events, refused, lost and
// rejoining agents, a recorder that is away, a lost supervisor, physical faults.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <set>

#include "core/model/parameters.hpp"
#include "core/sim/physics_check.hpp"
#include "core/sim/plant.hpp"
#include "runtime/command_admission.hpp"
#include "runtime/event_ledger.hpp"
#include "runtime/event_reports.hpp"
#include "runtime/latency_histogram.hpp"
#include "runtime/lifecycle.hpp"
#include "runtime/lockstep_gate.hpp"
#include "runtime/messages.hpp"
#include "runtime/node.hpp"
#include "runtime/trajectory_batcher.hpp"
#include "runtime/vehicle_roster.hpp"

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
  /// States kept for a recorder that has not confirmed them yet (about 0.5 kB
  /// each). Lockstep never runs more than half of them ahead of the recorder.
  std::size_t recording_buffer = 16384;
};

class PlantNode : private dds::Lifecycle {
 public:
  PlantNode(const dds::NodeOptions& options, const PlantOptions& plant_options, dds::ShutdownSignals& signals);
  ~PlantNode() { node_.stop_listening(); }
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;
  /// Runs to the last step. Throws on any failure (after publishing it).
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override;
  /// Lockstep or realtime to the last step; throws dds::Stopped on a physical fault.
  void on_follow() override;
  /// The recording handed over and the final state acknowledged; fails a run whose recording is not complete.
  std::string on_done() override;
  void on_end(dds::Phase phase, const std::exception& why) override;
  std::int64_t step() const override { return k_; }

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
  /// What the plant knows of the recorder.
  struct Recorder {
    std::optional<std::uint32_t> incarnation;  ///< the one that takes part
    bool away = false;                         ///< its liveliness lapsed; the rows from `acknowledged` are kept
    std::int64_t away_at_step = 0;
    bool lapsed = false;                   ///< its status is lost (noted once per lapse)
    std::int64_t confirmed_when_lost = 0;  ///< rows it had confirmed when it went away
    /// Lockstep: since when the run has been held at the recording window (the recorder is alive but behind).
    std::optional<std::chrono::steady_clock::time_point> held_since;
  };

  void on_command(const dds::CommandSample& c, const dds::SampleInfo& info, int topic_vehicle);
  void reject(const std::string& reason, std::int64_t step);
  void on_disturbance(const DisturbanceEvent& e);
  void on_recorded(const dds::Recorded& m);
  void on_status(const dds::StatusMessage& m, const dds::SampleInfo& info);
  void apply(const std::vector<dds::VehicleRoster::Event>& events);
  void vehicle_lost(int vehicle, const dds::VehicleRoster::Agent& agent);
  void incident(dds::IncidentKind kind, int vehicle, double latency, const std::string& message);
  void start();
  /// What each vehicle's assigned agent answered last (for the lockstep gate).
  dds::LockstepGate::Answers answers() const;
  bool answered(std::int64_t k) const;
  bool streams_matched() const;
  void wait_for_grant(std::int64_t k, double timeout);
  void wait_for_commands(std::int64_t k);
  /// Lockstep: steps as far as the commands, grants and the recorder allow.
  void advance();
  /// Lockstep: waits, with watchdogs on progress and on lost vehicles, until advance() finished the run.
  void follow_lockstep();
  /// What the lockstep run waits for while paused ("vehicle 2 (no agent), the recorder"); empty when not paused.
  std::string paused_for() const;
  /// Publishes PAUSED (what the run waits for) or RUNNING when that changed
  /// from `said`, which it updates; true if it did.
  bool say_whether_paused(std::string& said);
  /// After the last step: until every vehicle's agent reported the end of
  /// its part (bounded by --step-timeout). One lost meanwhile fails a
  /// lockstep run (and a realtime one with --on-vehicle-loss abort).
  void wait_for_the_agents();
  /// Waits (bounded, lock released) until the recorder holds every incident
  /// and report this plant wrote: before its final status, which the
  /// recorder writes the summary on.
  void deliver_events();
  void watch_lost_vehicles(dds::Watchdog& rejoin);
  /// Notices the recorder going away and coming back (then sends it the kept states again).
  void watch_recorder();
  /// Sends the kept states again when the present recorder's confirmations stop (recording_buffer.hpp).
  void resend_unconfirmed_rows();
  /// Lockstep: notes whether the run is held at the recording window.
  void note_recorder_lag();
  /// Held at the recording window for more than a second: a pause, bounded by --rejoin-timeout.
  bool recorder_behind() const;
  void run_realtime();
  void wait_for_deadline(std::int64_t k);
  std::string stall_reason(std::int64_t k, double bound) const;
  void publish_state(std::int64_t k);
  void publish_progress(std::int64_t k);
  /// The plant's current state as step k's sample.
  dds::PlantSample sample(std::int64_t k, const std::array<dds::HeldCommand, kVehicles>& held,
                          std::uint32_t flags) const;
  void publish(const dds::PlantSample& sample);
  /// Writes the batches not sent yet (the node's own thread, lock released).
  void write_trajectory();
  /// Tells the recorder (an incident) of states dropped before it confirmed them.
  void report_lost_rows();
  /// The newest commands, as held from now on.
  std::array<dds::HeldCommand, kVehicles> hold() const;
  void integrate(std::int64_t k);
  /// After the final state: the answers to it, for the recorder.
  void publish_epilogue();
  std::string missing_vehicles() const;
  void fail_if_peer_failed() const;
  /// Throws once the run waits for a disturbance this plant refused.
  void fail_if_a_needed_disturbance_was_refused();
  /// Waits (bounded) until the recorder confirmed every row; why not, if it
  /// did not. Waits for a recorder that is away only when the run is done.
  std::optional<std::string> hand_over_the_recording(bool run_done);
  /// Publishes the epilogue if the last state's answers are in, writes the
  /// rest of the trajectory and hands the recording over (not after an
  /// interruption); once. Returns why a run that is done cannot count as
  /// a success (its recording is not complete).
  std::optional<std::string> close_the_recording(dds::Phase phase);
  /// Waits (bounded, lock released) for the recorder's acknowledgements, and the agents' with `states`.
  void wait_for_acknowledgements(bool states);

  dds::NodeOptions options_;
  PlantOptions plant_options_;
  Scenario scenario_;
  double h_;
  std::int64_t h_ns_;  ///< h in nanoseconds, for the realtime deadlines
  /// How long the present recorder may confirm nothing before it gets the kept states again: twice the lease.
  dds::TrajectoryBatcher::Buffer::Clock::duration recorder_silence_;
  std::int64_t last_step_;
  bool lockstep_;
  dds::Node node_;
  std::array<const dds::Reader*, kVehicles> commands_{};  ///< one per vehicle, on its own topic
  dds::Publication<dds::PlantSample> states_;             ///< per step, for the agents
  dds::TrajectoryBatcher trajectory_;                     ///< the same samples in batches, kept for the recorder
  dds::Publication<dds::Progress> progress_;
  dds::Publication<dds::Assignment> assignments_;
  dds::Publication<dds::Incident> incidents_;
  dds::EventReporter reports_;
  dds::CommandAdmission admission_;
  Plant plant_;
  DisturbanceSchedule disturbances_;
  dds::EventIntake<DisturbanceEvent> disturbance_intake_;  ///< the disturbances admitted, by number
  std::uint32_t rejected_disturbances_ = 0;
  dds::NeededRefusal needed_refusal_;  ///< a disturbance the run needs was refused
  dds::LockstepGate gate_;             ///< lockstep: when state k+1 may come, and why not
  std::optional<dds::RunAnnouncement> run_;
  dds::VehicleRoster roster_;
  std::set<std::uint32_t> agents_ended_;  ///< the agents (incarnations) that reported a final status
  std::array<Vehicle, kVehicles> vehicles_;
  Recorder recorder_;
  bool recording_ = false;  ///< a recorder takes part (the run info says so)
  std::int64_t rows_closed_ = 0;
  size_t lost_reported_ = 0;              ///< ranges of trajectory_.buffer().lost() reported
  std::int64_t last_lost_reported_ = -1;  ///< the end of the newest range as reported             ///< rows 0 ..
                                          ///< rows_closed_-1 can be recorded from what was published
  std::array<dds::HeldCommand, kVehicles> applied_;  ///< held over the previous step
  dds::PlantSample last_state_;                      ///< re-sent to a rejoining agent
  std::int64_t k_ = 0;                               ///< the step whose state was published last
  std::int64_t progress_reported_ = -1;
  bool stepping_ = false;  ///< advance() may step (lockstep, after state 0)
  bool finished_ = false;
  bool state_published_ = false;
  bool epilogue_published_ = false;
  bool recording_closed_ = false;
  std::chrono::steady_clock::time_point started_;  ///< when the run started (after start-up)
  std::optional<PhysicsFault> fault_;
  std::uint32_t rejected_commands_ = 0;
  std::map<std::string, std::uint32_t> rejection_reasons_;
  std::uint64_t deadline_misses_ = 0;
  dds::Pacer pacer_;
  std::int64_t start_ns_ = 0;            ///< realtime: when step 0 was integrated [ns, CLOCK_MONOTONIC]
  double lateness_ = 0.0;                ///< realtime: how late the last step began after its deadline [s]
  dds::LatencyHistogram step_lateness_;  ///< realtime: every step's lateness
};

}  // namespace barsim::plant
