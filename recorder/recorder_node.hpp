// barsim-recorder --out DIR: a passive participant that writes the run
// directory (trajectory.csv, events.csv, summary.json, scenario.toml) from
// what the plant sends on barsim/trajectory, so that a lockstep run gives
// exactly the rows of `barsim sim` (RecorderLogic). It confirms the rows it
// holds on barsim/recorded, so that the plant keeps what it has not
// confirmed and can send it again. This is the wiring: the topics, the
// lifecycle and the follow loop around RecorderLogic.
#pragma once

#include <filesystem>

#include "recorder/recorder_logic.hpp"
#include "runtime/process/node.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::recorder {

class RecorderNode : private dds::Lifecycle, private RecorderTransport {
 public:
  RecorderNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, std::filesystem::path out);
  void run();

 private:
  // The lifecycle (dds::drive).
  void on_start() override;
  void on_follow() override;
  std::string on_done() override;
  /// Writes the run directory with what ended the run, unless it is written.
  void on_end(dds::Phase phase, const std::exception& why) override;
  std::int64_t step() const override { return logic_.progress(); }

  // The transport (RecorderLogic).
  void drain() override { node_.pump(0.0); }
  const dds::PeerStatus* plant() const override { return node_.peers().find(dds::Role::kPlant, 0); }
  std::optional<std::string> plant_lost() const override { return node_.peers().lost({dds::Role::kPlant}); }
  void confirm(std::int64_t rows) override { recorded_.write(dds::Recorded{node_.incarnation(), rows}); }

  dds::NodeOptions options_;
  Scenario scenario_;
  std::filesystem::path out_;
  dds::Node node_;
  const dds::Reader* trajectory_ = nullptr;
  dds::Publication<dds::Recorded> recorded_;
  RecorderLogic logic_;
};

}  // namespace barsim::recorder
