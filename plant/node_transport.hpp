// The PlantTransport over the middleware: the plant's publications on its
// node, the state batches written for the recorder, and the waits for their
// acknowledgements (which release the node's lock).
#pragma once

#include <array>

#include "plant/plant_transport.hpp"
#include "runtime/process/event_reports.hpp"
#include "runtime/process/node.hpp"
#include "runtime/process/trajectory_batcher.hpp"

namespace barsim::plant {

class NodeTransport final : public PlantTransport {
 public:
  /// recording_buffer: the states kept for the recorder (--recording-buffer).
  NodeTransport(dds::Node& node, std::size_t recording_buffer);

  void publish_state(const dds::PlantSample& state) override { states_.write(state); }
  void publish_progress(const dds::Progress& progress) override { progress_.write(progress); }
  void publish_assignment(const dds::Assignment& assignment) override { assignments_.write(assignment); }
  void publish_incident(const dds::Incident& incident) override { incidents_.write(incident); }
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
  void wake() override { node_.notify(); }
  void log(const std::string& line) override;
  const dds::PeerTable& peers() const override { return node_.peers(); }
  bool agents_matched() const override;
  bool recorder_matched() const override { return trajectory_.writer().matched() >= 1; }
  Clock::time_point now() const override { return Clock::now(); }
  std::int64_t wall_clock_ns() const override { return dds::wall_clock_ns(); }

  /// The commands' readers, one per vehicle on its own topic (the node subscribed them).
  void set_command_readers(const std::array<const dds::Reader*, kVehicles>& readers) { commands_ = readers; }
  const std::array<const dds::Reader*, kVehicles>& command_readers() const { return commands_; }
  const dds::Writer<dds::PlantSample>& state_writer() const { return states_.writer(); }
  const dds::Writer<dds::StateBatch>& trajectory_writer() const { return trajectory_.writer(); }
  dds::TrajectoryBatcher::Buffer& recording() { return trajectory_.buffer(); }
  /// Writes the batches not sent yet (the node's own thread, lock released).
  void write_trajectory();
  /// Waits (bounded, lock released) for the recorder's acknowledgements, and the agents' with `states`.
  void wait_for_acknowledgements(bool states, double timeout);
  /// Waits (bounded, lock released) until the recorder holds every incident and report this plant wrote.
  void deliver_events(double timeout);

 private:
  dds::Node& node_;
  std::array<const dds::Reader*, kVehicles> commands_{};
  dds::Publication<dds::PlantSample> states_;  ///< per step, for the agents
  dds::TrajectoryBatcher trajectory_;          ///< the same samples in batches, kept for the recorder
  dds::Publication<dds::Progress> progress_;
  dds::Publication<dds::Assignment> assignments_;
  dds::Publication<dds::Incident> incidents_;
  dds::EventReporter reports_;
};

}  // namespace barsim::plant
