// barsim-supervisor: SupervisorLogic (the scenario's timeline: the run's
// announcement, setpoints, disturbances, time grants and end) wired to a
// dds::Node.
#pragma once

#include <optional>

#include "runtime/process/node.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "supervisor/supervisor_logic.hpp"

namespace barsim::supervisor {

class SupervisorNode : private dds::Lifecycle, private SupervisorTransport {
 public:
  SupervisorNode(const dds::NodeOptions& options, const SupervisorOptions& supervisor, dds::ShutdownSignals& signals);
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override;
  void on_follow() override;
  std::string on_done() override;
  void on_end(dds::Phase, const std::exception&) override {}
  std::int64_t step() const override { return logic_.plant_step(); }

  // The transport (SupervisorLogic).
  void announce(const dds::RunAnnouncement& run) override { runs_.write(run); }
  void publish_setpoint(const SetpointEvent& e) override { setpoints_.write(e); }
  void publish_disturbance(const DisturbanceEvent& e) override { disturbances_.write(e); }
  void publish_grant(const dds::TimeGrant& grant) override { grants_.write(grant); }
  void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) override {
    node_.publish_status(phase, step, message);
  }
  void note(const std::string& line) override;
  const dds::PeerTable& peers() const override { return node_.peers(); }
  std::optional<dds::RunAnnouncement> holder_of_the_run() const override { return node_.holder_of_the_run(); }

  void wait_for_participants();

  dds::NodeOptions options_;
  Scenario scenario_;
  dds::Node node_;
  dds::Publication<dds::RunAnnouncement> runs_;
  dds::Publication<SetpointEvent> setpoints_;
  dds::Publication<DisturbanceEvent> disturbances_;
  dds::Publication<dds::TimeGrant> grants_;
  SupervisorLogic logic_;
};

}  // namespace barsim::supervisor
