// The bridge kit's agent: AgentLogic (the agent side of the protocol for one
// vehicle, docs/bridge.md) wired to a dds::Node. States, setpoints and grants
// are handled at once in the middleware's delivery thread, which answers
// them (the per-step hot path); the node's own thread joins the run, follows
// the plant and finishes. barsim-uav-agent is this with barsim's law
// (uav_agent/).
#pragma once

#include <memory>

#include "barsim/bridge.hpp"
#include "bridge/agent_logic.hpp"
#include "runtime/process/event_reports.hpp"
#include "runtime/process/node.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/vehicle_description.hpp"

namespace barsim::bridge {

class AgentNode : private dds::Lifecycle, private AgentTransport {
 public:
  /// vehicle is 1 or 2; the law is made once the scenario is read.
  AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle, const LawFactory& make_law);
  ~AgentNode() override { node_.stop_listening(); }
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override;
  void on_follow() override;
  std::string on_done() override;
  void on_end(dds::Phase, const std::exception&) override { reports_.deliver(options_.step_timeout); }
  std::int64_t step() const override { return logic_.answered(); }

  // The transport (AgentLogic).
  void publish_command(const dds::CommandSample& command) override { commands_.write(command); }
  void publish_measurement(const dds::MeasurementSample& measurement) override { measurements_.write(measurement); }
  void report_applied(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step) override {
    reports_.applied(kind, sequence, step);
  }
  void report_rejected(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step,
                       const std::string& reason) override {
    reports_.rejected(kind, sequence, step, reason);
  }
  void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) override {
    node_.publish_status(phase, step, message);
  }
  void note(const std::string& line) override;
  void notify() override { node_.notify(); }
  const dds::PeerTable& peers() const override { return node_.peers(); }

  /// Waits until the run's recorder has acknowledged this vehicle's description.
  void deliver_description();
  /// Waits for the plant's assignment of this vehicle. While another live
  /// agent flies it, waits up to about two leases (that agent may have just
  /// died: a service manager's immediate restart), then throws Refused.
  void wait_for_assignment();

  dds::NodeOptions options_;
  Scenario scenario_;
  int vehicle_;
  // The law, made before the node joins the domain (a bad one joins nothing).
  Vehicle vehicle_description_;  ///< what the law is told of its vehicle
  std::unique_ptr<Law> law_;
  ControllerParameters described_;  ///< the law's gains as barsim/vehicle says them
  dds::Node node_;
  const dds::Reader* states_ = nullptr;
  dds::Publication<dds::CommandSample> commands_;
  dds::Publication<dds::MeasurementSample> measurements_;
  dds::Publication<dds::VehicleDescription> descriptions_;
  dds::EventReporter reports_;
  AgentLogic logic_;
};

}  // namespace barsim::bridge
