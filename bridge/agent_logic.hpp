// The agent side of the protocol for one vehicle, with no middleware in it
// (docs/bridge.md, steps 7 to 10 and "The phases of an agent"): what the
// agent does with each state, assignment, setpoint and time grant, the
// command it answers with, and when its part is over. It speaks through an
// AgentTransport: AgentNode implements it over a dds::Node, the unit tests
// with a fake. Waits stay in the wiring: the logic says when a wait is over
// (predicates) and why one failed (reasons).
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "barsim/bridge.hpp"
#include "core/control/sensor.hpp"
#include "core/scenario/scenario.hpp"
#include "runtime/protocol/event_ledger.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/peers.hpp"

namespace barsim::bridge {

/// Another agent flies this vehicle: this one leaves without claiming it.
class Refused : public dds::Withdrawn {
 public:
  using dds::Withdrawn::Withdrawn;
};

/// What the agent's logic writes and says, and what it knows of the others.
class AgentTransport {
 public:
  virtual ~AgentTransport() = default;
  virtual void publish_command(const dds::CommandSample& command) = 0;
  /// barsim/measurement/N: what the law was given of a state (before its command).
  virtual void publish_measurement(const dds::MeasurementSample& measurement) = 0;
  /// barsim/report: a setpoint applied at a step, or rejected while at a step and why.
  virtual void report_applied(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step) = 0;
  virtual void report_rejected(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step,
                               const std::string& reason) = 0;
  virtual void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) = 0;
  /// A line of the process's log (after its name).
  virtual void note(const std::string& line) = 0;
  /// The final state is answered: wakes the node's thread (answers are made
  /// on the middleware's delivery thread).
  virtual void notify() = 0;
  virtual const dds::PeerTable& peers() const = 0;
};

/// Where the agent is in the run.
enum class AgentStage {
  kStarting,        ///< joining the run: states are kept, not answered
  kFlying,          ///< answering every state under the plant's assignment
  kAwaitingReturn,  ///< the plant lost the vehicle (no answer within its lease); waiting to be given it back
  kFinished,        ///< the final state is answered
};

/// Whom the plant's latest assignment gives the vehicle to.
enum class Holder { kNobody, kThisAgent, kAnotherAgent };

class AgentLogic {
 public:
  /// incarnation: this process's. The scenario, the law, the vehicle and
  /// the transport must outlive the logic.
  AgentLogic(const Scenario& scenario, dds::ClockMode clock, std::uint32_t incarnation, Law& law,
             const Vehicle& vehicle, AgentTransport& transport);

  // The samples, from the handlers (the lock of the node held).
  void on_state(const dds::PlantSample& m);
  void on_setpoint(const SetpointEvent& e);
  void on_grant(const dds::TimeGrant& grant) { grant_ = grant; }
  void on_assignment(const dds::Assignment& m);
  /// Answers every pending state it can (lockstep: once its setpoints are in).
  void advance();

  // Joining the run.
  /// Throws when the plant was interrupted (dds::Interrupted), or failed,
  /// stopped or is gone (std::runtime_error).
  void check_the_plant() const;
  Holder holder() const;
  /// Why the agent leaves when another agent has held the vehicle for bound seconds (Refused).
  std::string flown_by_another(double bound) const;
  /// The vehicle is this agent's (holder() is kThisAgent): answers from now on.
  void start_answering();

  // Following the plant.
  /// Throws what the agent must not survive: check_the_plant()'s; the
  /// vehicle taken over by another agent (Refused); a setpoint the run
  /// needs refused for longer than dds::NeededRefusal's grace.
  void check_the_run();
  /// Why the run cannot go on, if it cannot: a setpoint it needs was
  /// refused (needed by the state to answer next in lockstep, by the newest
  /// state answered in realtime).
  std::optional<std::string> needed_setpoint_refusal() const;
  bool finished() const { return stage_ == AgentStage::kFinished; }
  /// The agent waits for someone else: the plant paused, or its vehicle lost.
  bool held() const;
  std::string stall_reason(double bound) const;
  /// DONE's message: "done at step 800; 0 states skipped; 1 setpoints rejected".
  std::string done_report() const;

  AgentStage stage() const { return stage_; }
  /// The newest state answered, -1 before the first (since the latest rejoin).
  std::int64_t answered() const { return answered_; }

 private:
  /// This agent flies the vehicle now, under the epoch it answers.
  bool flying() const;
  /// Lockstep: every setpoint effective by step k is held.
  bool covered(std::int64_t k) const;
  void answer(const dds::PlantSample& sample);
  /// The plant's state k carries this vehicle's previous answer: resumes from its onboard state.
  void resume(State& state, const dds::HeldCommand& previous);
  /// A status step: the newest state answered, 0 before the first.
  std::int64_t status_step() const { return std::max<std::int64_t>(answered_, 0); }

  const Scenario& scenario_;
  double h_;
  bool lockstep_;
  std::uint32_t incarnation_;
  int index_;
  Law& law_;
  const Vehicle& vehicle_;
  AgentTransport& transport_;
  VehicleSensor sensor_;  ///< what the law is given of each state (the scenario's [sensing])
  AgentStage stage_ = AgentStage::kStarting;
  std::optional<dds::Assignment> assignment_;  ///< the plant's latest word on who flies this vehicle
  std::uint32_t epoch_ = 0;                    ///< of the assignment this agent answers under
  Setpoint setpoint_;                          ///< in force
  SetpointSchedule setpoints_;
  dds::EventIntake<SetpointEvent> setpoint_intake_;  ///< the setpoints admitted, by number
  std::optional<dds::TimeGrant> grant_;
  dds::NeededRefusal needed_refusal_;
  std::uint32_t setpoints_rejected_ = 0;
  std::deque<dds::PlantSample> pending_;  ///< states received and not answered, oldest first
  std::int64_t answered_ = -1;
  std::uint64_t skipped_states_ = 0;
};

}  // namespace barsim::bridge
