// barsim-supervisor: the scenario's timeline. Announces the run, issues
// setpoints and disturbance pulses with their effective sim times, grants the
// plant a horizon ahead of time (conservative time management: every event
// effective by the horizon is issued before the grant), and ends the run.
#pragma once

#include <optional>

#include "runtime/lifecycle.hpp"
#include "runtime/node.hpp"

namespace barsim::supervisor {

struct SupervisorOptions {
  double horizon = 10.0;  ///< sim time granted ahead of the plant [s] (docs/runtime.md, "Time")
  bool recorder = true;   ///< a recorder takes part; wait for it and announce it
};

class SupervisorNode : private dds::Lifecycle {
 public:
  SupervisorNode(const dds::NodeOptions& options, const SupervisorOptions& supervisor, dds::ShutdownSignals& signals);
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override;
  void on_follow() override { follow_the_plant(); }
  std::string on_done() override;
  void on_end(dds::Phase, const std::exception&) override {}
  std::int64_t step() const override { return plant_step(); }

  void wait_for_participants();
  /// Throws dds::PlaceTaken if another supervisor announced this run id first.
  void yield_to_an_earlier_announcement() const;
  /// Issues every event effective at or before step horizon, then the grant.
  void grant(std::int64_t horizon);
  void follow_the_plant();
  void wait_for_recorder();
  std::int64_t plant_step() const;
  void fail_if_peer_failed() const;
  std::string phase_at(std::int64_t step) const;

  dds::NodeOptions options_;
  SupervisorOptions supervisor_;
  Scenario scenario_;
  double h_;
  std::int64_t last_step_;
  std::int64_t horizon_steps_;
  dds::Node node_;
  dds::Publication<dds::RunAnnouncement> runs_;
  dds::Publication<SetpointEvent> setpoints_;
  dds::Publication<DisturbanceEvent> disturbances_;
  dds::Publication<dds::TimeGrant> grants_;
  size_t setpoints_issued_ = 0;
  size_t disturbances_issued_ = 0;
  std::int64_t granted_ = -1;
  std::int64_t plant_step_ = 0;  ///< from barsim/progress
};

}  // namespace barsim::supervisor
