#include "runtime/event_reports.hpp"

namespace barsim::dds {

EventReporter::EventReporter(Participant& participant, Role role, int id, std::string origin)
    : publication_(participant, kReportTopic), role_(role), id_(id), origin_(std::move(origin)) {}

void EventReporter::applied(ReportKind kind, std::uint32_t sequence, std::int64_t step) {
  write(kind, sequence, true, step, "");
}

void EventReporter::rejected(ReportKind kind, std::uint32_t sequence, std::int64_t step, const std::string& reason) {
  if (++rejections_[kind] > kMaxRejectionReports) return;
  write(kind, sequence, false, step, reason);
}

void EventReporter::write(ReportKind kind, std::uint32_t sequence, bool applied, std::int64_t step,
                          const std::string& reason) {
  publication_.write(EventReport{role_, id_, origin_, kind, sequence, applied, step, reason});
}

}  // namespace barsim::dds
