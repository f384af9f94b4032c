// The plant's transport in memory: every message the logic writes is kept in
// order, the peers are a PeerTable the test feeds, and both clocks stand
// still until the test moves them.
#pragma once

#include <string>
#include <vector>

#include "plant/plant_transport.hpp"

namespace barsim::plant::test {

class FakeTransport final : public PlantTransport {
 public:
  struct Report {
    dds::ReportKind kind;
    std::uint32_t sequence;
    std::int64_t step;
    bool applied;
    std::string reason;
  };
  struct Status {
    dds::Phase phase;
    std::int64_t step;
    std::string message;
  };

  void publish_state(const dds::PlantSample& state) override { states.push_back(state); }
  void publish_progress(const dds::Progress& p) override { progress.push_back(p); }
  void publish_assignment(const dds::Assignment& a) override { assignments.push_back(a); }
  void publish_incident(const dds::Incident& i) override { incidents.push_back(i); }
  void report_applied(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step) override {
    reports.push_back({kind, sequence, step, true, ""});
  }
  void report_rejected(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step,
                       const std::string& reason) override {
    reports.push_back({kind, sequence, step, false, reason});
  }
  void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) override {
    statuses.push_back({phase, step, message});
  }
  void wake() override { ++wakes; }
  void log(const std::string& line) override { logs.push_back(line); }
  const dds::PeerTable& peers() const override { return peer_table; }
  bool agents_matched() const override { return agents_match; }
  bool recorder_matched() const override { return recorder_match; }
  Clock::time_point now() const override { return clock; }
  std::int64_t wall_clock_ns() const override { return wall_ns; }

  /// Both clocks move on by `seconds`.
  void wait(double seconds) {
    clock += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    wall_ns += static_cast<std::int64_t>(seconds * 1e9);
  }
  /// The steps of the states published, in order.
  std::vector<std::int64_t> steps() const {
    std::vector<std::int64_t> out;
    for (const dds::PlantSample& s : states) out.push_back(s.step);
    return out;
  }
  std::vector<std::string> incident_texts() const {
    std::vector<std::string> out;
    for (const dds::Incident& i : incidents) out.push_back(i.message);
    return out;
  }

  std::vector<dds::PlantSample> states;
  std::vector<dds::Progress> progress;
  std::vector<dds::Assignment> assignments;
  std::vector<dds::Incident> incidents;
  std::vector<Report> reports;
  std::vector<Status> statuses;
  std::vector<std::string> logs;
  int wakes = 0;
  bool agents_match = true;
  bool recorder_match = true;
  Clock::time_point clock = Clock::time_point() + std::chrono::hours(1);
  std::int64_t wall_ns = 1'700'000'000'000'000'000;
  dds::PeerTable peer_table{{}, [this] { return clock; }};
};

}  // namespace barsim::plant::test
