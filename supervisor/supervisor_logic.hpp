// The supervisor's part of a run, with no middleware in it: the scenario's
// timeline. It announces the run, issues setpoints and disturbance pulses
// with their effective sim times, grants the plant a horizon ahead of time
// (conservative time management, docs/runtime.md "Time": every event
// effective by the horizon is issued before the grant), says which phase of
// the timeline the plant is in, and knows when the run is over. It speaks
// through a SupervisorTransport: SupervisorNode implements it over a
// dds::Node, the unit tests with a fake. Waits stay in the wiring: the logic
// says when a wait is over (predicates) and why one failed (reasons).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/peers.hpp"

namespace barsim::supervisor {

struct SupervisorOptions {
  double horizon = 10.0;  ///< sim time granted ahead of the plant [s] (docs/runtime.md, "Time")
  bool recorder = true;   ///< a recorder takes part; wait for it and announce it
};

/// Who this supervisor is in its run.
struct SupervisorIdentity {
  std::string run_id;
  int domain = 0;
  std::uint32_t incarnation = 0;
  std::string origin;  ///< pid@host
  dds::ClockMode clock = dds::ClockMode::kLockstep;
};

/// What the supervisor's logic writes and says, and what it knows of the others.
class SupervisorTransport {
 public:
  virtual ~SupervisorTransport() = default;
  virtual void announce(const dds::RunAnnouncement& run) = 0;
  virtual void publish_setpoint(const SetpointEvent& e) = 0;
  virtual void publish_disturbance(const DisturbanceEvent& e) = 0;
  virtual void publish_grant(const dds::TimeGrant& grant) = 0;
  virtual void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) = 0;
  /// A line of the process's log (after its name).
  virtual void note(const std::string& line) = 0;
  virtual const dds::PeerTable& peers() const = 0;
  /// The live announcement that holds this run's id (runtime/protocol/run_lobby.hpp).
  virtual std::optional<dds::RunAnnouncement> holder_of_the_run() const = 0;
};

class SupervisorLogic {
 public:
  /// The scenario and the transport must outlive the logic.
  SupervisorLogic(const Scenario& scenario, const SupervisorOptions& options, SupervisorIdentity identity,
                  SupervisorTransport& transport);

  /// barsim/progress: the plant is at this step.
  void on_progress(std::int64_t step) { plant_step_ = step; }

  // Joining the run.
  /// Announces the run (announced_ns: now, on dds::wall_clock_ns()) and says it waits for the plant.
  void announce(std::int64_t announced_ns);
  /// Throws when a peer ended the run (PeerTable::throw_if_ended) or the plant is gone.
  void check_the_peers() const;
  /// Throws dds::PlaceTaken if another supervisor announced this run id
  /// first, or (before the first grant) the run's plant is already stepping.
  void check_the_place() const;
  /// Who the run still waits for before it starts: "plant", "recorder".
  std::vector<std::string> missing() const;
  /// Everyone is ready: the first grant.
  void start();

  // Following the plant.
  /// Keeps the grant at least half a horizon ahead of the plant, and says
  /// when the plant enters another phase of the timeline. Throws
  /// dds::PlaceTaken first if the run turns out to be another's (check_the_place).
  void advance();
  bool finished() const;
  /// The plant is paused (waiting for an agent or the recorder).
  bool held() const;
  std::int64_t plant_step() const { return plant_step_; }
  std::string stall_reason(double bound) const;

  // Finishing.
  /// The recorder has written the run (at once without a recorder). Throws
  /// when it is gone and the plant has left: nobody will say how the run ended.
  bool recorder_done() const;
  /// Says the run is over; returns DONE's message.
  std::string finish();

  /// The newest step granted, -1 before the first grant.
  std::int64_t granted() const { return granted_; }
  std::int64_t horizon_steps() const { return horizon_steps_; }

 private:
  /// Issues every event effective at or before step horizon, then the grant.
  void grant(std::int64_t horizon);
  /// The newest event in force at step: its label, or what it is.
  std::string phase_at(std::int64_t step) const;

  const Scenario& scenario_;
  SupervisorOptions options_;
  SupervisorIdentity identity_;
  SupervisorTransport& transport_;
  double h_;
  std::int64_t last_step_;
  std::int64_t horizon_steps_;
  size_t setpoints_issued_ = 0;
  size_t disturbances_issued_ = 0;
  std::int64_t granted_ = -1;
  std::int64_t plant_step_ = 0;  ///< from barsim/progress
  std::string phase_;            ///< the latest phase said
};

}  // namespace barsim::supervisor
