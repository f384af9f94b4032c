#include "runtime/protocol/vehicle_roster.hpp"

#include <algorithm>

namespace barsim::dds {

bool VehicleRoster::owns(int vehicle, std::uint32_t incarnation) const {
  const std::optional<Agent>& o = slot(vehicle).owner;
  return o && o->incarnation == incarnation;
}

VehicleRoster::Event VehicleRoster::assign(int vehicle, const Agent& agent) {
  Slot& s = slot(vehicle);
  const Change change = s.lost ? Change::kRejoined : Change::kAssigned;
  s.owner = agent;
  s.lost = false;
  ++s.epoch;
  std::erase_if(s.candidates, [&](const Agent& c) { return c.incarnation == agent.incarnation; });
  return Event{change, vehicle, agent, std::nullopt};
}

std::vector<VehicleRoster::Event> VehicleRoster::ready(int vehicle, const Agent& agent) {
  Slot& s = slot(vehicle);
  if (!s.owner) return {assign(vehicle, agent)};
  if (s.owner->incarnation == agent.incarnation) return {};
  const bool waiting = std::any_of(s.candidates.begin(), s.candidates.end(),
                                   [&](const Agent& c) { return c.incarnation == agent.incarnation; });
  if (!waiting) s.candidates.push_back(agent);
  return {};
}

std::vector<VehicleRoster::Event> VehicleRoster::left(int vehicle, std::uint32_t incarnation, bool finished) {
  Slot& s = slot(vehicle);
  if (s.owner && s.owner->incarnation == incarnation) {
    if (finished) return {};
    std::vector<Event> events{Event{Change::kLost, vehicle, *s.owner, std::nullopt}};
    s.owner.reset();
    s.lost = true;
    if (!s.candidates.empty()) events.push_back(assign(vehicle, s.candidates.front()));
    return events;
  }
  const auto candidate = std::find_if(s.candidates.begin(), s.candidates.end(),
                                      [&](const Agent& c) { return c.incarnation == incarnation; });
  if (candidate == s.candidates.end()) return {};
  Event refused{Change::kRefused, vehicle, *candidate, s.owner};
  s.candidates.erase(candidate);
  return {refused};
}

}  // namespace barsim::dds
