// barsim-uav-agent --vehicle N: one vehicle's onboard stack. For each state
// it computes the vehicle's command with its own law, integrator and
// attitude loop (core VehicleController) and publishes the thrust vector, at
// once, in Cyclone's delivery thread (the per-step hot path).
#pragma once

#include <deque>
#include <optional>

#include "core/control/vehicle_controller.hpp"
#include "runtime/convert.hpp"
#include "runtime/event_ledger.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"

namespace barsim::agent {

/// Another agent flies this vehicle: this one leaves without claiming it.
class Refused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Setpoints beyond these are refused: the law needs a bar that is not vertical.
inline constexpr double kMaxSetpointDistance = 1000.0;  // [m] from the origin
inline constexpr double kMaxSetpointPitch = 1.4835298641951802;  // [rad], 85 deg

class AgentNode {
 public:
  /// vehicle is 1 or 2.
  AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle);
  ~AgentNode() { node_.stop_listening(); }
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;
  void run();

 private:
  void start();
  void on_state(const barsim_msg_SystemState& m);
  /// Answers every pending state it can (lockstep: once its setpoints are in).
  void advance();
  bool covered(std::int64_t k) const;
  void answer(const dds::PlantSample& state);
  /// Waits, with a watchdog on progress, until the final state is answered.
  void follow_the_plant();
  std::string stall_reason(double bound) const;
  void fail_if_plant_failed() const;
  void on_setpoint(const barsim_msg_Setpoint& m);
  /// Why a setpoint from the wire is refused, if it is (docs/reliability.md).
  std::optional<std::string> setpoint_problem(const SetpointEvent& e);
  /// Waits for the plant's assignment of this vehicle; throws Refused if it went to another agent.
  void wait_for_assignment();

  dds::NodeOptions options_;
  Scenario scenario_;
  int vehicle_;
  int index_;
  double h_;
  bool lockstep_;
  dds::Node node_;
  const dds::Subscription<barsim_msg_SystemState>* states_ = nullptr;
  dds::Publication<barsim_msg_VehicleCommand> commands_;
  dds::Publication<barsim_msg_VehicleDescription> descriptions_;
  VehicleController controller_;
  SetpointSchedule setpoints_;
  dds::EventLedger setpoint_numbers_;  ///< the setpoints admitted, by number
  std::optional<barsim_msg_TimeGrant> grant_;
  std::optional<dds::RunAnnouncement> run_;
  std::optional<std::pair<std::uint32_t, std::string>> assignment_;  ///< incarnation and origin assigned this vehicle
  std::uint32_t setpoints_rejected_ = 0;
  dds::PeerTable peers_;
  std::deque<dds::PlantSample> pending_;  ///< states received and not answered, oldest first
  bool answering_ = false;                ///< start() is over
  std::int64_t answered_ = -1;
  std::uint64_t skipped_states_ = 0;
  bool final_answered_ = false;
};

}  // namespace barsim::agent
