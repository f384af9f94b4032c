// Unilateral cables: which cables are taut, and what happened to them inside
// one step (a cable going slack, a slack cable snapping taut with an
// impulse). The plant writes a CableStep per step; the in-process loop and
// the distributed recorder carry it into the step record unchanged, so sim
// and run report the same events, to the bit.
#pragma once

#include <array>
#include <cstdint>

#include "core/model/parameters.hpp"

namespace barsim {

/// How the plant treats a cable whose tension would turn negative.
enum class CableModel {
  kHybrid,  ///< it goes slack; a slack cable snaps taut when it reaches its length (the default)
  kRigid,   ///< the run stops: the rigid-link model of the paper no longer holds
};

struct CableSettings {
  CableModel model = CableModel::kHybrid;
  /// Coefficient of restitution e of a snap, 0 (inelastic) to 1 (elastic).
  double restitution = 0.0;
  /// A snap whose separating speed is below this rebounds inelastically
  /// (e = 0): the minimum that keeps a bouncing cable from chattering in
  /// ever shorter bounces [m/s].
  double min_rebound_speed = 0.05;
  /// Width of the time bracket at which an event's root finding stops [s].
  double event_tolerance = 1e-13;
};

enum class CableEventKind : std::uint8_t {
  kSlack = 1,  ///< a taut cable's tension crossed zero
  kSnap = 2,   ///< a slack cable reached its length while separating: an impulse along it
};

struct CableEvent {
  double t = 0.0;  ///< when [s]
  int cable = 0;   ///< index 0 or 1 (cable of vehicle id 1 or 2)
  CableEventKind kind = CableEventKind::kSlack;
  double impulse = 0.0;      ///< [N s] along the cable (a snap; 0 for a slack event)
  double energy_lost = 0.0;  ///< kinetic energy the snap removed [J] (>= 0)
  bool taut_after = false;   ///< the cable's mode right after the event
};

/// At most this many cable events in one step; a step with more is a fault
/// (the cables chatter faster than the step can say).
inline constexpr int kMaxCableEvents = 8;

/// The cables over one step: their mode at its end, the impulse each
/// received in it, and its events in time order.
struct CableStep {
  std::array<bool, kVehicles> taut{true, true};
  std::array<double, kVehicles> impulse{};  ///< [N s], summed over the step's snaps
  std::array<CableEvent, kMaxCableEvents> events{};
  int event_count = 0;
};

}  // namespace barsim
