// summary.json's `cables`, streamed from the step records' cable events: no
// equation (the events are the plant's, core/sim/cable_events.hpp).

#include "core/run/cable_summary.hpp"

#include <fmt/format.h>

namespace barsim {

void CableSummaryBuilder::add(const StepRecord& r) {
  const CableStep& c = r.cables;
  for (int k = 0; k < c.event_count; ++k) event(c.events[static_cast<std::size_t>(k)], r.step);
  // The modes at the record's time: the initial ones at the first, and a
  // change whose event is not in the records (a missing row) at its time.
  for (std::size_t j = 0; j < kVehicles; ++j) {
    if (!c.taut[j] && !slack_since_[j]) went_slack(j, r.t);
    if (c.taut[j] && slack_since_[j]) went_taut(j, r.t);
  }
  last_t_ = r.t;
}

void CableSummaryBuilder::event(const CableEvent& e, std::int64_t step) {
  if (log_.size() < kCableListLimit) {
    log_.push_back({e, step});
  } else if (log_truncated_++ == 0) {
    first_unlisted_ = e.t;
  }
  const auto j = static_cast<std::size_t>(e.cable);
  if (e.kind == CableEventKind::kSlack) {
    ++summary_.slack_count[j];
    if (!slack_since_[j]) went_slack(j, e.t);
    return;
  }
  ++summary_.snap_count;
  summary_.energy_lost += e.energy_lost;
  if (summary_.snaps.size() < kCableListLimit) {
    summary_.snaps.push_back(e);
  } else {
    ++summary_.snaps_truncated;
  }
  if (e.taut_after && slack_since_[j]) went_taut(j, e.t);  // a snap that rebounds leaves it slack
}

void CableSummaryBuilder::went_slack(std::size_t j, double t) {
  slack_since_[j] = t;
  listed_[j].reset();
  if (summary_.slack_intervals.size() < kCableListLimit) {
    listed_[j] = summary_.slack_intervals.size();
    summary_.slack_intervals.push_back({static_cast<int>(j) + 1, t, std::nullopt, 0.0});
  } else {
    ++summary_.slack_intervals_truncated;
  }
}

void CableSummaryBuilder::went_taut(std::size_t j, double t) {
  const double duration = t - *slack_since_[j];
  summary_.slack_time[j] += duration;
  if (listed_[j]) {
    SlackInterval& interval = summary_.slack_intervals[*listed_[j]];
    interval.end = t;
    interval.duration = duration;
  }
  slack_since_[j].reset();
  listed_[j].reset();
}

CableSummary CableSummaryBuilder::finish() const {
  CableSummary s = summary_;
  for (std::size_t j = 0; j < kVehicles; ++j) {
    if (!slack_since_[j]) continue;
    const double duration = last_t_ - *slack_since_[j];
    s.slack_time[j] += duration;
    if (listed_[j]) s.slack_intervals[*listed_[j]].duration = duration;
  }
  return s;
}

nlohmann::json cables_json(const CableSummary& s) {
  nlohmann::json intervals = nlohmann::json::array();
  for (const SlackInterval& i : s.slack_intervals) {
    intervals.push_back({{"cable", i.vehicle},
                         {"start_s", i.start},
                         {"end_s", i.end ? nlohmann::json(*i.end) : nlohmann::json(nullptr)},
                         {"duration_s", i.duration}});
  }
  nlohmann::json snaps = nlohmann::json::array();
  for (const CableEvent& e : s.snaps) {
    snaps.push_back({{"t_s", e.t},
                     {"cable", e.cable + 1},
                     {"impulse_N_s", e.impulse},
                     {"energy_lost_J", e.energy_lost},
                     {"taut_after", e.taut_after}});
  }
  return {{"slack_intervals", intervals},
          {"slack_intervals_truncated", s.slack_intervals_truncated},
          {"snaps", snaps},
          {"snaps_truncated", s.snaps_truncated},
          {"slack_time_s", s.slack_time},
          {"slack_count", s.slack_count},
          {"snap_count", s.snap_count},
          {"energy_lost_J", s.energy_lost}};
}

std::string cable_event_text(const CableEvent& e) {
  const int vehicle = e.cable + 1;
  if (e.kind == CableEventKind::kSlack) return fmt::format("cable {} went slack", vehicle);
  return fmt::format("cable {} snapped {}: impulse {:.3g} N s, {:.3g} J lost", vehicle,
                     e.taut_after ? "taut" : "and rebounded slack", e.impulse, e.energy_lost);
}

}  // namespace barsim
