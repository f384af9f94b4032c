// barsim-plant: owns the physical world (core Plant) and sim time. The
// protocol is PlantLogic's (plant_logic.hpp); this is its wiring on a node:
// subscriptions to the logic's handlers, its outputs to publications
// (node_transport.hpp), and the waits, which run the node's loop over the
// logic's predicates. Lockstep steps in Cyclone's delivery thread (the
// per-step hot path, the node's reaction); realtime paces the steps to the
// wall clock.
#pragma once

#include <chrono>
#include <optional>

#include "plant/node_transport.hpp"
#include "plant/plant_logic.hpp"
#include "runtime/process/node.hpp"
#include "runtime/protocol/lifecycle.hpp"

namespace barsim::plant {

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
  std::int64_t step() const override { return logic_.step(); }

  /// Waits for both vehicles' agents and the run info, checks it and the streams' matches.
  void start();
  void wait_for_grant(std::int64_t k, double timeout);
  void wait_for_commands(std::int64_t k);
  /// Lockstep: the follow loop, until advance() finished the run.
  void follow_lockstep();
  void run_realtime();
  /// Realtime: the node's work until step k's deadline, then the commands that came by it.
  void wait_for_deadline(std::int64_t k);
  /// Closes the recording and hands it over (not after an interruption);
  /// once. Returns why a run that is done cannot count as a success.
  std::optional<std::string> close_the_recording(dds::Phase phase);
  /// Waits (bounded) until the recorder confirmed every row; why not, if it
  /// did not. Waits for a recorder that is away only when the run is done.
  std::optional<std::string> hand_over_the_recording(bool run_done);
  /// Waits (bounded) for every agent's final status, before the plant's own.
  void wait_for_the_agents();
  /// Waits (bounded) until the recorder holds every incident and report, before the final status.
  void deliver_events();

  dds::NodeOptions options_;
  PlantOptions plant_options_;
  Scenario scenario_;
  dds::Node node_;
  NodeTransport transport_;
  PlantLogic logic_;
  std::chrono::steady_clock::time_point started_;  ///< when the run started (after start-up)
  dds::Pacer pacer_;
  std::int64_t h_ns_;          ///< h in nanoseconds, for the realtime deadlines
  std::int64_t start_ns_ = 0;  ///< realtime: when step 0 was integrated [ns, CLOCK_MONOTONIC]
};

}  // namespace barsim::plant
