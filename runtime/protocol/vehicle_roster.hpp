// Who flies each vehicle: the plant's side of barsim/assignment, without DDS.
// The first agent that declares itself ready for a vehicle gets it. Another
// agent for the same vehicle waits as a candidate while the first one is
// live: if the first is lost (a service manager restarting a dead agent at
// once), the candidate takes over; if the candidate gives up and leaves, it
// was refused. An agent that was lost and comes back (it was frozen, not
// dead) takes its vehicle back, as a restarted one would. Every assignment
// gets a new epoch, so that an agent knows when it must resume from the
// onboard state the plant holds.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model/parameters.hpp"

namespace barsim::dds {

class VehicleRoster {
 public:
  struct Agent {
    std::uint32_t incarnation = 0;
    std::string origin;  ///< pid@host
  };
  enum class Change {
    kAssigned,  ///< a vehicle that had no agent yet got one
    kLost,      ///< its agent died (or stopped answering past its lease)
    kRejoined,  ///< a lost vehicle got an agent again: a candidate, a new agent, or the lost one back
    kRefused,   ///< a candidate left without ever flying the vehicle
  };
  struct Event {
    Change change;
    int vehicle;                 ///< 1 or 2
    Agent agent;                 ///< the agent the change is about
    std::optional<Agent> owner;  ///< kRefused: the agent that flies the vehicle
  };

  /// An agent for vehicle declared itself ready (or running).
  std::vector<Event> ready(int vehicle, const Agent& agent);
  /// An agent's process left: finished (its vehicle stays assigned; the run
  /// is over for it) or not (lost, if it flew the vehicle).
  std::vector<Event> left(int vehicle, std::uint32_t incarnation, bool finished);

  const std::optional<Agent>& owner(int vehicle) const { return slot(vehicle).owner; }
  bool owns(int vehicle, std::uint32_t incarnation) const;
  /// Its agent was lost and nobody took over yet.
  bool lost(int vehicle) const { return slot(vehicle).lost; }
  std::uint32_t epoch(int vehicle) const { return slot(vehicle).epoch; }

 private:
  struct Slot {
    std::optional<Agent> owner;
    std::vector<Agent> candidates;  ///< waiting, oldest first
    bool lost = false;
    std::uint32_t epoch = 0;
  };
  Slot& slot(int vehicle) { return slots_.at(static_cast<size_t>(vehicle - 1)); }
  const Slot& slot(int vehicle) const { return slots_.at(static_cast<size_t>(vehicle - 1)); }
  /// Gives the vehicle to agent.
  Event assign(int vehicle, const Agent& agent);

  std::array<Slot, kVehicles> slots_;
};

}  // namespace barsim::dds
