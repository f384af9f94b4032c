// What the plant's logic (plant_logic.hpp) needs of the world outside it:
// the messages it writes, what it knows of its peers and the clocks. The
// node implements it over the middleware (node_transport.hpp), the unit
// tests in memory (tests/unit/plant/fake_transport.hpp). Nothing here
// blocks: the waits stay in the node.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/peers.hpp"

namespace barsim::plant {

class PlantTransport {
 public:
  using Clock = std::chrono::steady_clock;

  virtual ~PlantTransport() = default;
  /// Step k's state for the agents (barsim/state).
  virtual void publish_state(const dds::PlantSample& state) = 0;
  virtual void publish_progress(const dds::Progress& progress) = 0;
  virtual void publish_assignment(const dds::Assignment& assignment) = 0;
  virtual void publish_incident(const dds::Incident& incident) = 0;
  /// The plant applied event `sequence` at step (barsim/report).
  virtual void report_applied(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step) = 0;
  /// The plant rejected a command or an event, and why (barsim/report).
  virtual void report_rejected(dds::ReportKind kind, std::uint32_t sequence, std::int64_t step,
                               const std::string& reason) = 0;
  virtual void publish_status(dds::Phase phase, std::int64_t step, const std::string& message) = 0;
  /// The node's own thread has work: a batch of the recording closed, the run finished or stopped.
  virtual void wake() = 0;
  /// A line of the plant's log ("plant: " is added).
  virtual void log(const std::string& line) = 0;
  /// What the plant knows of the others (their status).
  virtual const dds::PeerTable& peers() const = 0;
  /// The agents' state readers and command writers are matched.
  virtual bool agents_matched() const = 0;
  /// The recorder's trajectory reader is matched.
  virtual bool recorder_matched() const = 0;
  virtual Clock::time_point now() const = 0;
  /// Wall-clock time [ns since the epoch], to age the commands.
  virtual std::int64_t wall_clock_ns() const = 0;
};

}  // namespace barsim::plant
