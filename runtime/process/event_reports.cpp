#include "runtime/process/event_reports.hpp"

namespace barsim::dds {

EventReporter::EventReporter(Node& node) : node_(node), publication_(node.participant(), kReportTopic) {
  node_.after_pump([this] { write_queued(); });
}

void EventReporter::applied(ReportKind kind, std::uint32_t sequence, std::int64_t step) {
  queue(kind, sequence, true, step, "");
}

void EventReporter::rejected(ReportKind kind, std::uint32_t sequence, std::int64_t step, const std::string& reason) {
  if (++rejections_[kind] > kMaxRejectionReports) return;
  queue(kind, sequence, false, step, reason);
}

void EventReporter::queue(ReportKind kind, std::uint32_t sequence, bool applied, std::int64_t step,
                          const std::string& reason) {
  queued_.push_back(EventReport{node_.role(), node_.id(), node_.origin(), kind, sequence, applied, step, reason});
  node_.notify();  // the node's thread writes it after its pump
}

void EventReporter::write_queued() {
  if (queued_.empty()) return;
  std::vector<EventReport> reports;
  reports.swap(queued_);
  node_.unlocked([&] {
    for (const EventReport& r : reports) publication_.write(r);
    return true;
  });
}

bool EventReporter::deliver(double timeout) {
  write_queued();
  return node_.unlocked([&] { return publication_.writer().wait_for_acks(timeout); });
}

}  // namespace barsim::dds
