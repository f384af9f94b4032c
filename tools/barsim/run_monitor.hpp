// What barsim run sees of its run over DDS: the runs announced on its domain
// (a run id in use), the processes' status and the plant's progress.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "core/scenario/scenario.hpp"
#include "runtime/process/main_support.hpp"
#include "runtime/process/node.hpp"
#include "runtime/protocol/peers.hpp"
#include "runtime/protocol/run_lobby.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {

/// What the launcher sees of its run on the status topic, and of the runs
/// announced on its domain.
class RunMonitor {
 public:
  /// On the launcher's resolved configuration (its own participant carries no step).
  explicit RunMonitor(const dds::NodeConfig& node);
  void poll();
  /// Throws PlaceTaken if a run with this id is under way on the domain (its
  /// supervisor announced it, or its processes are there), once discovery
  /// has heard every writer it matched for a while (runtime/process/node.cpp).
  void refuse_a_run_id_in_use(const dds::NodeConfig& node, const dds::ShutdownSignals& signals);
  std::int64_t plant_step() const { return step_; }
  bool plant_running() const;
  const std::string& phase() const { return phase_; }

 private:
  static dds::Participant& joined(dds::Participant& participant, const std::string& run_id);
  std::unique_ptr<dds::Participant> participant_;
  dds::RunLobby lobby_;  ///< before the readers: their handlers use them
  dds::PeerTable peers_;
  std::set<std::uint32_t> heard_;      ///< the live status instances, by incarnation
  std::unique_ptr<dds::Reader> runs_;  ///< the lobby
  std::unique_ptr<dds::Reader> statuses_;
  std::unique_ptr<dds::Reader> progress_;
  std::int64_t step_ = -1;
  std::string phase_ = "starting";
};

/// The progress line: simulated time and step of the run's, the speed
/// against the wall clock once running, the supervisor's phase.
std::string progress_text(const RunOptions& o, const Scenario& s, const RunMonitor& monitor, double wall_running);

}  // namespace barsim::cli
