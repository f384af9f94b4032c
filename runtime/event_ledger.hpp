// Which of a run's numbered events (setpoints, disturbances) a node holds.
// The supervisor numbers them 1..total; a reader admits each number once,
// so a duplicate or a number outside the run (a stray publisher) is refused
// instead of being mistaken for the event it shadows.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace barsim::dds {

class EventLedger {
 public:
  /// kind names the events in messages ("setpoint"); total is the scenario's count.
  EventLedger(std::string kind, std::uint32_t total) : kind_(std::move(kind)), held_(total, false) {}
  /// Why event `sequence` cannot be admitted, or nothing (it is then held).
  std::optional<std::string> admit(std::uint32_t sequence);
  /// Every event numbered 1..issued is held.
  bool holds_first(std::uint32_t issued) const;
  /// The lowest number in 1..issued not held, if any.
  std::optional<std::uint32_t> first_missing(std::uint32_t issued) const;

 private:
  std::string kind_;
  std::vector<bool> held_;  ///< [sequence - 1]
};

}  // namespace barsim::dds
