#include "runtime/event_reports.hpp"

namespace barsim::dds {

EventReporter::EventReporter(const Partitions& partitions, Role role, int id, std::string origin)
    : publication_(partitions, kReportTopic), role_(role), id_(id), origin_(std::move(origin)) {}

void EventReporter::applied(int kind, std::uint32_t sequence, std::int64_t step) {
  write(kind, sequence, true, step, "");
}

void EventReporter::rejected(int kind, std::uint32_t sequence, std::int64_t step, const std::string& reason) {
  if (++rejections_[kind] > kMaxRejectionReports) return;
  write(kind, sequence, false, step, reason);
}

void EventReporter::write(int kind, std::uint32_t sequence, bool applied, std::int64_t step,
                          const std::string& reason) {
  barsim_msg_EventReport m{};
  m.role = static_cast<std::int32_t>(role_);
  m.id = id_;
  m.origin = const_cast<char*>(origin_.c_str());
  m.kind = kind;
  m.sequence_number = sequence;
  m.applied = applied;
  m.step = step;
  m.reason = const_cast<char*>(reason.c_str());
  publication_.write(m);
}

}  // namespace barsim::dds
