// A process's reports of what it did with the events and commands it
// received (barsim/report): applied at a step, or rejected and why. The
// recorder puts them into events.csv and summary.json.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "runtime/messages.hpp"
#include "runtime/middleware.hpp"

namespace barsim::dds {

class EventReporter {
 public:
  /// At most this many rejections of one kind are reported one by one; the
  /// process's own counts say how many there were in all.
  static constexpr std::uint32_t kMaxRejectionReports = 100;

  EventReporter(Participant& participant, Role role, int id, std::string origin);
  void applied(ReportKind kind, std::uint32_t sequence, std::int64_t step);
  void rejected(ReportKind kind, std::uint32_t sequence, std::int64_t step, const std::string& reason);

 private:
  void write(ReportKind kind, std::uint32_t sequence, bool applied, std::int64_t step, const std::string& reason);

  Publication<EventReport> publication_;
  Role role_;
  int id_;
  std::string origin_;
  std::map<ReportKind, std::uint32_t> rejections_;  ///< reported so far, by kind
};

}  // namespace barsim::dds
