// The bridge kit's agent: the agent side of the protocol for one vehicle
// (docs/bridge.md). For each state it asks the vehicle's law for the command
// and publishes it at once, in Cyclone's delivery thread (the per-step hot
// path). barsim-uav-agent is this with barsim's law (uav_agent/).
#pragma once

#include <deque>
#include <memory>
#include <optional>

#include "barsim/bridge.hpp"
#include "runtime/event_ledger.hpp"
#include "runtime/event_reports.hpp"
#include "runtime/lifecycle.hpp"
#include "runtime/messages.hpp"
#include "runtime/node.hpp"
#include "runtime/vehicle_description.hpp"

namespace barsim::bridge {

/// Another agent flies this vehicle: this one leaves without claiming it.
class Refused : public dds::Withdrawn {
 public:
  using dds::Withdrawn::Withdrawn;
};

class AgentNode : private dds::Lifecycle {
 public:
  /// vehicle is 1 or 2; the law is made once the scenario is read.
  AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle, const LawFactory& make_law);
  ~AgentNode() { node_.stop_listening(); }
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override { start(); }
  void on_follow() override { follow_the_plant(); }
  std::string on_done() override;
  void on_end(dds::Phase, const std::exception&) override;
  std::int64_t step() const override { return answered_; }

  /// The plant's latest word on who flies this vehicle.
  struct Assignment {
    std::uint32_t incarnation = 0;  ///< 0: nobody (the vehicle was lost)
    std::string origin;
    std::uint32_t epoch = 0;
  };

  void start();
  /// Waits until the run's recorder has acknowledged this vehicle's description.
  void deliver_description();
  void on_state(const dds::PlantSample& m);
  void on_assignment(const dds::Assignment& m);
  /// Answers every pending state it can (lockstep: once its setpoints are in).
  void advance();
  bool covered(std::int64_t k) const;
  /// This agent flies the vehicle now.
  bool flying() const;
  void answer(const dds::PlantSample& sample);
  /// Waits, with a watchdog on progress, until the final state is answered.
  void follow_the_plant();
  /// Lockstep: throws once the run waits for a setpoint this agent refused.
  void fail_if_a_needed_setpoint_was_refused();
  std::string stall_reason(double bound) const;
  void fail_if_plant_failed() const;
  void on_setpoint(const SetpointEvent& e);
  /// Waits for the plant's assignment of this vehicle. While another live
  /// agent flies it, waits up to about two leases (that agent may have just
  /// died: a service manager's immediate restart), then throws Refused.
  void wait_for_assignment();

  dds::NodeOptions options_;
  Scenario scenario_;
  int vehicle_;
  int index_;
  double h_;
  bool lockstep_;
  // The law, made before the node joins the domain (a bad one joins nothing).
  Vehicle vehicle_description_;  ///< what the law is told of its vehicle
  std::unique_ptr<Law> law_;
  ControllerParameters described_;  ///< the law's gains as barsim/vehicle says them
  dds::Node node_;
  const dds::Reader* states_ = nullptr;
  dds::Publication<dds::CommandSample> commands_;
  dds::Publication<dds::VehicleDescription> descriptions_;
  dds::EventReporter reports_;
  Setpoint setpoint_;  ///< in force
  SetpointSchedule setpoints_;
  dds::EventIntake<SetpointEvent> setpoint_intake_;  ///< the setpoints admitted, by number
  std::optional<dds::TimeGrant> grant_;
  std::optional<Assignment> assignment_;
  std::uint32_t epoch_ = 0;                ///< of the assignment this agent answers under
  bool waiting_to_be_given_back_ = false;  ///< the plant lost this vehicle; this agent is alive
  dds::NeededRefusal needed_refusal_;      ///< a setpoint the run needs was refused
  std::uint32_t setpoints_rejected_ = 0;
  std::deque<dds::PlantSample> pending_;  ///< states received and not answered, oldest first
  bool answering_ = false;                ///< start() is over
  std::int64_t answered_ = -1;
  std::uint64_t skipped_states_ = 0;
  bool final_answered_ = false;
};

}  // namespace barsim::bridge
