// A process's reports of what it did with the events and commands it
// received (barsim/report): applied at a step, or rejected and why. The
// recorder puts them into events.csv and summary.json.
//
// Reports are made where the events are handled, often in a listener on the
// middleware's delivery thread, and written by the node's own thread after
// its next pump: the report writer keeps every sample until the recorder
// acknowledges it, so a burst of them (a thousand disturbances at one step)
// makes a write wait for acknowledgements, which Cyclone DDS processes on
// the delivery thread that the write would hold.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "runtime/process/node.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::dds {

class EventReporter {
 public:
  /// At most this many rejections of one kind are reported one by one; the
  /// process's own counts say how many there were in all.
  static constexpr std::uint32_t kMaxRejectionReports = 100;

  /// The node's reports, as its role and id, written after each of its pumps.
  explicit EventReporter(Node& node);
  void applied(ReportKind kind, std::uint32_t sequence, std::int64_t step);
  void rejected(ReportKind kind, std::uint32_t sequence, std::int64_t step, const std::string& reason);
  /// From the node's own thread: writes the queued reports, then waits up
  /// to timeout seconds until every reader matched holds them all (the
  /// recorder, before this process's final status); false if one does not.
  bool deliver(double timeout);

 private:
  void queue(ReportKind kind, std::uint32_t sequence, bool applied, std::int64_t step, const std::string& reason);
  /// From the node's own thread, with its lock released while writing.
  void write_queued();

  Node& node_;
  Publication<EventReport> publication_;
  std::vector<EventReport> queued_;
  std::map<ReportKind, std::uint32_t> rejections_;  ///< reported so far, by kind
};

}  // namespace barsim::dds
