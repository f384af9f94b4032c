// barsim-recorder --out DIR: a passive participant that writes the run
// directory (trajectory.csv, summary.json) from what travels on the state
// topic: row k is the plant's state k with the commands the plant held over
// step k (carried by state k+1, and for the last step by the epilogue), so a
// lockstep run gives exactly the rows of `barsim sim`.
#pragma once

#include <filesystem>
#include <chrono>
#include <map>
#include <optional>

#include "core/sim/run_recorder.hpp"
#include "runtime/convert.hpp"
#include "runtime/node.hpp"
#include "runtime/peers.hpp"

namespace barsim::recorder {

/// Command latency and deadline statistics from the states' bookkeeping.
class CommandStatistics {
 public:
  /// next (state k+1, or the epilogue) tells which command was held over step k and how old it was.
  void add(std::int64_t k, const dds::PlantSample& next);
  nlohmann::json to_json() const;

 private:
  std::array<std::vector<double>, 2> ages_;
  std::array<std::int64_t, 2> misses_{0, 0};
};

class RecorderNode {
 public:
  RecorderNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, std::filesystem::path out);
  void run();

 private:
  void start();
  /// Writes every row whose state and held commands have arrived, in order.
  void emit_ready_rows();
  bool finished() const { return next_ > last_step_; }
  void finish(const std::string& status);
  /// The summary's status if another participant ended the run early.
  std::optional<std::string> why_the_run_ended() const;

  dds::NodeOptions options_;
  Scenario scenario_;
  std::int64_t last_step_;
  std::filesystem::path out_;
  dds::Node node_;
  const dds::Subscription<barsim_msg_StateBatch>* trajectory_ = nullptr;
  std::optional<dds::RunAnnouncement> run_;
  std::optional<RunRecorder> recorder_;
  std::chrono::steady_clock::time_point started_;
  dds::PeerTable peers_;
  std::map<std::int64_t, dds::PlantSample> pending_states_;
  std::optional<dds::PlantSample> epilogue_;
  std::vector<RunIncident> incidents_;
  std::uint32_t rejected_commands_ = 0;
  std::int64_t next_ = 0;
  CommandStatistics statistics_;
};

}  // namespace barsim::recorder
