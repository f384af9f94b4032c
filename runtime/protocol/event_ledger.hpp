// Which of a run's numbered events (setpoints, disturbances) a node holds,
// and the checks an event from the wire passes before it is held. The
// supervisor numbers them 1..total; a reader admits each number once, so a
// duplicate or a number outside the run (a stray publisher) is refused
// instead of being mistaken for the event it shadows.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/sim/event_limits.hpp"

namespace barsim::dds {

class EventLedger {
 public:
  /// kind names the events in messages ("setpoint"); total is the scenario's count.
  EventLedger(std::string kind, std::uint32_t total) : kind_(std::move(kind)), held_(total, false) {}
  /// Why event `sequence` cannot be admitted, or nothing (it is then held).
  std::optional<std::string> admit(std::uint32_t sequence);
  /// Why a sample numbered `sequence` cannot be the event of that number
  /// (outside the run, or already held), without holding it.
  std::optional<std::string> number_problem(std::uint32_t sequence) const;
  /// Notes that a sample numbered `sequence` was refused, and why.
  void refused(std::uint32_t sequence, const std::string& why);
  /// Every event numbered 1..issued is held.
  bool holds_first(std::uint32_t issued) const;
  /// The lowest number in 1..issued not held, if any.
  std::optional<std::uint32_t> first_missing(std::uint32_t issued) const;
  /// If the lowest number in 1..issued not held came in and was refused: why
  /// ("setpoint 2 was refused: position 1500 m from the origin ..."). The run
  /// cannot go on without it.
  std::optional<std::string> blocking_refusal(std::uint32_t issued) const;
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::vector<bool> held_;                        ///< [sequence - 1]
  std::map<std::uint32_t, std::string> refused_;  ///< the latest refusal of each number not held
};

/// When a process gives up on an event the run needs but that it refused:
/// once the refusal has stood for a grace period (the supervisor's own event,
/// written before its grant, may arrive just after a stray one).
class NeededRefusal {
 public:
  static constexpr std::chrono::milliseconds kGrace{500};
  /// refusal: why the first event the run needs now was refused, if it was.
  /// Returns it once it has stood for the grace period.
  std::optional<std::string> check(const std::optional<std::string>& refusal);

 private:
  std::optional<std::chrono::steady_clock::time_point> since_;
};

/// An event from the wire is held only if it is within the limits every
/// process applies (core/sim/event_limits.hpp), numbered as an event of the
/// run not held yet, and equal to this process's own scenario's event of
/// that number. Event is SetpointEvent or DisturbanceEvent.
template <typename Event>
class EventIntake {
 public:
  /// kind names the events ("setpoint"); scenario_events are this process's, numbered 1..N.
  EventIntake(std::string kind, const std::vector<Event>& scenario_events, double run_end)
      : ledger_(std::move(kind), static_cast<std::uint32_t>(scenario_events.size())),
        expected_(scenario_events),
        run_end_(run_end) {}

  /// Why the event cannot be held, or nothing (it is then held).
  std::optional<std::string> admit(const Event& e) {
    std::optional<std::string> problem = check(e);
    if (problem) {
      ledger_.refused(e.sequence, *problem);
      return problem;
    }
    return ledger_.admit(e.sequence);
  }
  const EventLedger& ledger() const { return ledger_; }

 private:
  std::optional<std::string> check(const Event& e) const {
    if (const auto limit = problem_of(e)) return limit->message();
    if (auto number = ledger_.number_problem(e.sequence)) return number;
    if (const auto differs = difference(e, expected_[e.sequence - 1])) {
      return "it differs from this process's scenario: " + *differs;
    }
    return std::nullopt;
  }
  std::optional<EventProblem> problem_of(const SetpointEvent& e) const { return setpoint_problem(e, run_end_); }
  std::optional<EventProblem> problem_of(const DisturbanceEvent& e) const { return disturbance_problem(e, run_end_); }

  EventLedger ledger_;
  std::vector<Event> expected_;
  double run_end_;
};

}  // namespace barsim::dds
