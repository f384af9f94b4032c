// summary.json's `cables` and events.csv's slack and snap rows, streamed
// from the step records' cable events (core/sim/cable_events.hpp) at the
// events' own times, not the rows': every step's events count, whatever
// record_every. Memory grows with the number of events only, and the lists
// stop at kCableListLimit entries (the totals count every event), so that a
// cable that chatters cannot fill the memory.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/model/parameters.hpp"
#include "core/run/step_record.hpp"

namespace barsim {

/// The most slack intervals, snaps and events.csv rows listed.
inline constexpr std::size_t kCableListLimit = 1000;

/// A time a cable spent slack.
struct SlackInterval {
  int vehicle = 0;            ///< 1 or 2: the cable of that vehicle
  double start = 0.0;         ///< [s] its slack event (the first sample, for a cable slack from the start)
  std::optional<double> end;  ///< [s] the snap that made it taut; nullopt while it is still slack
  double duration = 0.0;      ///< [s] to the end, or to the run's last sample while still slack
};

/// A cable event as events.csv lists it.
struct CableLogEntry {
  CableEvent event;
  std::int64_t step = 0;  ///< the row whose step it happened in (t in (t_{k-1}, t_k])
};

struct CableSummary {
  std::vector<SlackInterval> slack_intervals;         ///< by start, the first kCableListLimit
  std::int64_t slack_intervals_truncated = 0;         ///< intervals not listed
  std::vector<CableEvent> snaps;                      ///< in time order, the first kCableListLimit
  std::int64_t snaps_truncated = 0;                   ///< snaps not listed
  std::array<double, kVehicles> slack_time{};         ///< [s] each cable spent slack, every interval
  std::array<std::int64_t, kVehicles> slack_count{};  ///< slack events of each cable
  std::int64_t snap_count = 0;
  double energy_lost = 0.0;  ///< [J] over every snap
};

class CableSummaryBuilder {
 public:
  /// Takes the next step record (in time order; steps may be missing: a
  /// cable whose mode changed without its event in the records changes at
  /// the record's time).
  void add(const StepRecord& record);
  /// The summary at the last record added: a cable still slack is slack to its time.
  CableSummary finish() const;
  /// The first kCableListLimit events, for events.csv.
  const std::vector<CableLogEntry>& log() const { return log_; }
  /// How many events log() leaves out, and the time of the first of them.
  std::int64_t log_truncated() const { return log_truncated_; }
  double first_unlisted() const { return first_unlisted_; }

 private:
  void event(const CableEvent& e, std::int64_t step);
  void went_slack(std::size_t j, double t);
  void went_taut(std::size_t j, double t);

  CableSummary summary_;                                        ///< the closed intervals' totals so far
  std::array<std::optional<double>, kVehicles> slack_since_{};  ///< [s] while cable j is slack
  std::array<std::optional<std::size_t>, kVehicles> listed_{};  ///< its open interval's place in the list
  std::vector<CableLogEntry> log_;
  std::int64_t log_truncated_ = 0;
  double first_unlisted_ = 0.0;
  double last_t_ = 0.0;
};

/// summary.json's `cables` (docs/runtime.md).
nlohmann::json cables_json(const CableSummary& summary);

/// A cable event as the label of its events.csv row: "cable 2 went slack",
/// "cable 1 snapped taut: impulse 0.83 N s, 1.2 J lost".
std::string cable_event_text(const CableEvent& e);

}  // namespace barsim
