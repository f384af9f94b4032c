// The plant's admission of a vehicle command (docs/reliability.md, "What the
// plant does with commands" in docs/bridge.md), without DDS: a command is
// admitted only if it is for a vehicle of the run, on that vehicle's topic, from the agent the roster
// assigned it to, finite in every field, with a plausible thrust, and for the
// step the plant takes commands for. Anything else is rejected with a reason
// that names the vehicle, the value and what was expected.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/model/parameters.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/vehicle_roster.hpp"

namespace barsim::dds {

class CommandAdmission {
 public:
  /// max_thrust_factor: a thrust above this times (m_j + m) g is implausible.
  CommandAdmission(const Model& model, ClockMode clock, double max_thrust_factor);

  /// Why the plant, whose newest state is step k, rejects the command that
  /// came on vehicle topic_vehicle's topic (nullopt: it admits it). newest: the step of the vehicle's newest admitted
  /// command from its current agent, if any (realtime takes only newer ones).
  std::optional<std::string> reason_to_reject(const CommandSample& c, int topic_vehicle, const VehicleRoster& roster,
                                              std::int64_t k, std::optional<std::int64_t> newest) const;
  /// The largest |thrust| admitted for vehicle index (0-based) [N].
  double thrust_limit(std::size_t index) const { return thrust_limit_.at(index); }

 private:
  ClockMode clock_;
  double max_thrust_factor_;
  std::array<double, kVehicles> thrust_limit_{};
};

}  // namespace barsim::dds
