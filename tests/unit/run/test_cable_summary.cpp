// summary.json's `cables` from hand-built step records: slack intervals at
// the events' own times, snaps, totals, a cable still slack at the end, and
// the lists' cap.
#include "core/run/cable_summary.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace barsim {
namespace {

constexpr double kStep = 0.01;  // [s]

/// Records 0 .. last, at k h: both cables taut, no events, unless `edit` changes record k.
template <typename Edit>
std::vector<StepRecord> records(std::int64_t last, Edit edit) {
  std::vector<StepRecord> out;
  for (std::int64_t k = 0; k <= last; ++k) {
    StepRecord r;
    r.step = k;
    r.t = static_cast<double>(k) * kStep;
    edit(k, r.cables);
    out.push_back(r);
  }
  return out;
}

void add(CableStep& c, const CableEvent& e) { c.events[static_cast<std::size_t>(c.event_count++)] = e; }

CableSummary summary_of(const std::vector<StepRecord>& rs, CableSummaryBuilder& b) {
  for (const StepRecord& r : rs) b.add(r);
  return b.finish();
}

TEST(CableSummary, SlackIntervalsSnapsAndTotalsAtTheEventsTimes) {
  // Cable 2 slack at 1.2345 s and snapped taut at 1.5 s; cable 1 slack at
  // 1.7512 s to the end (2 s).
  const auto rs = records(200, [](std::int64_t k, CableStep& c) {
    if (k == 124) add(c, {1.2345, 1, CableEventKind::kSlack, 0.0, 0.0, false});
    if (k == 150) {
      add(c, {1.5, 1, CableEventKind::kSnap, 0.83, 1.2, true});
      c.impulse[1] = 0.83;
    }
    if (k == 176) add(c, {1.7512, 0, CableEventKind::kSlack, 0.0, 0.0, false});
    c.taut = {k < 176, k < 124 || k >= 150};
  });
  CableSummaryBuilder b;
  const CableSummary s = summary_of(rs, b);
  ASSERT_EQ(s.slack_intervals.size(), 2u);
  EXPECT_EQ(s.slack_intervals[0].vehicle, 2);
  EXPECT_EQ(s.slack_intervals[0].start, 1.2345);
  EXPECT_EQ(s.slack_intervals[0].end, 1.5);
  EXPECT_EQ(s.slack_intervals[0].duration, 1.5 - 1.2345);
  EXPECT_EQ(s.slack_intervals[1].vehicle, 1);
  EXPECT_EQ(s.slack_intervals[1].start, 1.7512);
  EXPECT_EQ(s.slack_intervals[1].end, std::nullopt) << "still slack at the end";
  EXPECT_EQ(s.slack_intervals[1].duration, 2.0 - 1.7512) << "to the last sample";
  ASSERT_EQ(s.snaps.size(), 1u);
  EXPECT_EQ(s.snaps[0].t, 1.5);
  EXPECT_EQ(s.snaps[0].impulse, 0.83);
  EXPECT_EQ(s.slack_time, (std::array<double, kVehicles>{2.0 - 1.7512, 1.5 - 1.2345}));
  EXPECT_EQ(s.slack_count, (std::array<std::int64_t, kVehicles>{1, 1}));
  EXPECT_EQ(s.snap_count, 1);
  EXPECT_EQ(s.energy_lost, 1.2);
  EXPECT_EQ(s.slack_intervals_truncated + s.snaps_truncated, 0);

  const nlohmann::json j = cables_json(s);
  EXPECT_EQ(j["slack_intervals"][0],
            nlohmann::json({{"cable", 2}, {"start_s", 1.2345}, {"end_s", 1.5}, {"duration_s", 1.5 - 1.2345}}));
  EXPECT_TRUE(j["slack_intervals"][1]["end_s"].is_null());
  EXPECT_EQ(j["snaps"][0],
            nlohmann::json(
                {{"t_s", 1.5}, {"cable", 2}, {"impulse_N_s", 0.83}, {"energy_lost_J", 1.2}, {"taut_after", true}}));
  EXPECT_EQ(j["slack_time_s"], nlohmann::json({2.0 - 1.7512, 1.5 - 1.2345}));
  EXPECT_EQ(j["snap_count"], 1);
  EXPECT_EQ(j["energy_lost_J"], 1.2);

  ASSERT_EQ(b.log().size(), 3u);
  EXPECT_EQ(b.log()[1].step, 150);
  EXPECT_EQ(cable_event_text(b.log()[0].event), "cable 2 went slack");
  EXPECT_EQ(cable_event_text(b.log()[1].event), "cable 2 snapped taut: impulse 0.83 N s, 1.2 J lost");
}

TEST(CableSummary, ASnapThatReboundsLeavesTheCableSlack) {
  const auto rs = records(100, [](std::int64_t k, CableStep& c) {
    if (k == 10) add(c, {0.095, 0, CableEventKind::kSlack, 0.0, 0.0, false});
    if (k == 20) add(c, {0.195, 0, CableEventKind::kSnap, 0.5, 0.0, false});
    if (k == 30) add(c, {0.295, 0, CableEventKind::kSnap, 0.25, 0.125, true});
    c.taut[0] = k < 10 || k >= 30;
  });
  CableSummaryBuilder b;
  const CableSummary s = summary_of(rs, b);
  ASSERT_EQ(s.slack_intervals.size(), 1u);
  EXPECT_EQ(s.slack_intervals[0].end, 0.295);
  EXPECT_EQ(s.snap_count, 2);
  EXPECT_EQ(s.energy_lost, 0.125);
  EXPECT_EQ(cable_event_text(s.snaps[0]), "cable 1 snapped and rebounded slack: impulse 0.5 N s, 0 J lost");
}

TEST(CableSummary, ACableSlackFromTheStartOrWhoseEventIsMissingChangesAtTheRecordsTime) {
  // Cable 1 slack from the first sample; cable 2's slack and snap events were
  // in rows the recording misses (steps 5 to 9 absent).
  std::vector<StepRecord> rs = records(20, [](std::int64_t k, CableStep& c) {
    c.taut = {k >= 3, k < 5 || k >= 8};
    if (k == 3) add(c, {0.025, 0, CableEventKind::kSnap, 0.1, 0.01, true});
  });
  rs.erase(rs.begin() + 5, rs.begin() + 10);
  CableSummaryBuilder b;
  const CableSummary s = summary_of(rs, b);
  ASSERT_EQ(s.slack_intervals.size(), 1u) << "cable 2 was taut at every record";
  EXPECT_EQ(s.slack_intervals[0].start, 0.0);
  EXPECT_EQ(s.slack_intervals[0].end, 0.025);

  rs = records(20, [](std::int64_t k, CableStep& c) { c.taut[1] = k < 5 || k >= 8; });
  rs.erase(rs.begin() + 6, rs.begin() + 8);  // steps 6 and 7: cable 2 goes taut without its snap
  CableSummaryBuilder gaps;
  const CableSummary g = summary_of(rs, gaps);
  ASSERT_EQ(g.slack_intervals.size(), 1u);
  EXPECT_EQ(g.slack_intervals[0].start, 0.05);
  EXPECT_EQ(g.slack_intervals[0].end, 0.08);
}

TEST(CableSummary, AChatteringCableFillsTheListsOnlyToTheirCapAndTheTotalsCountEveryEvent) {
  const std::int64_t n = static_cast<std::int64_t>(kCableListLimit) + 500;
  const auto rs = records(2 * n, [](std::int64_t k, CableStep& c) {
    const double t = static_cast<double>(k) * kStep;
    if (k % 2 == 1) add(c, {t - 0.5 * kStep, 1, CableEventKind::kSlack, 0.0, 0.0, false});
    if (k % 2 == 0 && k > 0) add(c, {t - 0.25 * kStep, 1, CableEventKind::kSnap, 0.5, 0.25, true});
    c.taut[1] = k % 2 == 0;
  });
  CableSummaryBuilder b;
  const CableSummary s = summary_of(rs, b);
  EXPECT_EQ(s.slack_intervals.size(), kCableListLimit);
  EXPECT_EQ(s.slack_intervals_truncated, 500);
  EXPECT_EQ(s.snaps.size(), kCableListLimit);
  EXPECT_EQ(s.snaps_truncated, 500);
  EXPECT_EQ(s.snap_count, n);
  EXPECT_EQ(s.slack_count[1], n);
  EXPECT_EQ(s.energy_lost, 0.25 * static_cast<double>(n));
  EXPECT_NEAR(s.slack_time[1], 1.25 * kStep * static_cast<double>(n), 1e-9) << "unlisted intervals count";
  EXPECT_EQ(b.log().size(), kCableListLimit);
  EXPECT_EQ(b.log_truncated(), 2 * n - static_cast<std::int64_t>(kCableListLimit));
  EXPECT_EQ(b.first_unlisted(), 1001.0 * kStep - 0.5 * kStep) << "the 1001st event: the slack in step 1001";
}

}  // namespace
}  // namespace barsim
