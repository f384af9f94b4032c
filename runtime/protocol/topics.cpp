#include "runtime/protocol/topics.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace barsim::dds {

std::string run_partition(const std::string& run_id) { return "barsim.run." + run_id; }

const TopicSpec<CommandSample>& command_topic(int vehicle_id) {
  static_assert(kVehicles == 2, "a command topic per vehicle: BARSIM_TOPICS lists two");
  if (vehicle_id == 1) return kCommand1Topic;
  if (vehicle_id == 2) return kCommand2Topic;
  throw std::out_of_range(fmt::format("no command topic for vehicle {}: expected 1 or {}", vehicle_id, kVehicles));
}

const TopicSpec<MeasurementSample>& measurement_topic(int vehicle_id) {
  if (vehicle_id == 1) return kMeasurement1Topic;
  if (vehicle_id == 2) return kMeasurement2Topic;
  throw std::out_of_range(fmt::format("no measurement topic for vehicle {}: expected 1 or {}", vehicle_id, kVehicles));
}

}  // namespace barsim::dds
