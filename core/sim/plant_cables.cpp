// Hybrid cables: each cable is the unilateral constraint |p_i - (p + d_i n)|
// <= l_i with tension >= 0. Inside a substep the plant integrates in the
// current mode and looks for the first switching event: a taut cable's
// tension (companion eq. 13 with the mode's constraints) crossing zero, or a
// slack cable's chord reaching its length. It locates that instant
// (event_location.hpp), integrates to it, switches, and integrates the rest
// of the substep from there. The modes after a switch are decided by the
// tensions' complementarity problem (cable_lcp.hpp); a snap first takes the
// impulses of Newton's restitution law (cable_impact.hpp).

#include <cmath>
#include <limits>

#include "core/model/constraints.hpp"
#include "core/sim/cable_impact.hpp"
#include "core/sim/cable_lcp.hpp"
#include "core/sim/event_location.hpp"
#include "core/sim/plant.hpp"

namespace barsim {
namespace {

/// A slack cable snaps when its chord exceeds l_i (1 + this): a margin far
/// below any physical length that keeps a cable that has just gone slack,
/// exactly at its length, from snapping again at once.
constexpr double kLengthMargin = 1e-12;
/// Another slack cable whose chord is within l_j (1 - this) of its length,
/// separating, snaps in the same instant (jointly).
constexpr double kJoinMargin = 1e-9;
/// After the impulses, a cable separating at no less than -this m/s (times
/// max(1, its speed before)) holds its length; a faster shortening is a
/// rebound and leaves it slack.
constexpr double kHeldSpeed = 1e-9;
/// A snap slower than this [m/s] holds the cables it leaves at their length
/// shortening slower than this (their velocity constraints are projected
/// back: a correction below this speed).
constexpr double kSlowSnap = 1e-3;
/// Switches located in one substep before the plant calls the cables
/// chattering and finishes the substep without them.
constexpr int kMaxSwitches = 4 * kMaxCableEvents;

/// A taut cable whose tension over the RK4 stages stays above twice its
/// spread over them cannot be negative at the step's end (the last stage is
/// the end state to O(dt^2)): the screen that spares the taut steps one
/// tension solve each.
bool clear_of_zero(const Plant::StageTensions& stages, int i) {
  return stages.min[i] > 2.0 * (stages.max[i] - stages.min[i]);
}

}  // namespace

void Plant::hybrid_substep(double t0, double dt, const Loads& loads) {
  double done = 0.0;
  bool decided = false;  // the modes were chosen at the current instant
  for (int round = 0; round < kMaxSwitches; ++round) {
    const double rest = dt - done;
    StageTensions stages;
    const MechanicalState trial = advanced(x_, rest, loads, &stages);
    if (!decided && switch_at_start(t0 + done, loads, stages.first)) {
      decided = true;
      continue;
    }
    const Crossing crossing = first_crossing(trial, rest, loads, stages);
    if (crossing.cable < 0) {
      x_ = trial;
      note_tensions(stages);
      project(taut_);
      return;
    }
    x_ = advanced(x_, crossing.tau, loads, &stages);
    note_tensions(stages);
    done += crossing.tau;
    if (taut_[crossing.cable]) {
      go_slack(t0 + done, crossing.cable, loads);
    } else {
      snap(t0 + done, crossing.cable, loads);
    }
    decided = true;
  }
  diagnostics_.cables_chatter = true;
  x_ = advanced(x_, dt - done, loads, nullptr);
  project(taut_);
}

bool Plant::switch_at_start(double t, const Loads& loads, const std::array<double, kVehicles>& tension) {
  // The loads change at the step's start (the commands are held over it): a
  // taut cable may have to push at once under the new ones.
  bool pushes = false;
  for (int i = 0; i < kVehicles; ++i) pushes = pushes || (taut_[i] && tension[i] < 0.0);
  if (pushes) settle_modes(t, taut_, loads);
  return pushes;
}

double Plant::length_excess(const MechanicalState& x, int i) const {
  return cable_vector(*model_, x, i).norm() - model_->l(i) * (1.0 + kLengthMargin);
}

Plant::Crossing Plant::first_crossing(const MechanicalState& trial, double rest, const Loads& loads,
                                      const StageTensions& stages) const {
  // Event functions, < 0 before the event: -T_i for a taut cable, the
  // chord's excess over its length for a slack one.
  const auto event = [&](const MechanicalState& y, int i) {
    return taut_[i] ? -tensions_at(y, loads)[i] : length_excess(y, i);
  };
  Crossing first{std::numeric_limits<double>::infinity(), -1};
  for (int i = 0; i < kVehicles; ++i) {
    if (taut_[i] && clear_of_zero(stages, i)) continue;
    const double at_end = event(trial, i);
    if (!(at_end >= 0.0)) continue;
    const double at_start = event(x_, i);
    const auto at = [&](double tau) { return event(advanced(x_, tau, loads, nullptr), i); };
    const double tau =
        at_start >= 0.0 ? 0.0 : locate_crossing(at, 0.0, at_start, rest, at_end, settings_.cables.event_tolerance);
    if (tau < first.tau) first = Crossing{tau, i};
  }
  return first;
}

void Plant::go_slack(double t, int cable, const Loads& loads) {
  const CableModes held = taut_;
  taut_[cable] = false;
  record(CableEvent{t, cable, CableEventKind::kSlack, 0.0, 0.0, false});
  settle_modes(t, taut_, loads);
  project(held);
}

void Plant::snap(double t, int cable, const Loads& loads) {
  CableModes at_length = taut_;
  at_length[cable] = true;
  for (int j = 0; j < kVehicles; ++j) {
    const bool joins = !taut_[j] && j != cable &&
                       cable_vector(*model_, x_, j).norm() >= model_->l(j) * (1.0 - kJoinMargin) &&
                       separation_speed(*model_, x_, j) > 0.0;
    at_length[j] = at_length[j] || joins;
  }
  project_positions(*model_, x_, settings_.projection, at_length);
  const double energy_before = kinetic_energy(*model_, x_);
  const SnapSettings snap_settings{settings_.cables.restitution, settings_.cables.min_rebound_speed};
  const SnapOutcome outcome = resolve_snap(*model_, x_, at_length, snap_settings);
  // A slow snap holds every cable at its length that shortens slower than
  // kSlowSnap after it: the documented minimum that keeps two cables from
  // trading ever smaller snaps (each one's impulse slackening the other).
  // The tensions then decide which stay taut.
  const std::array<double, kVehicles>& before = outcome.separation_before;
  const bool slow = before[cable] < kSlowSnap;
  CableModes holds{false, false};
  for (int j = 0; j < kVehicles; ++j) {
    const double held = slow ? kSlowSnap : kHeldSpeed * std::max(1.0, std::abs(before[j]));
    holds[j] = at_length[j] && outcome.separation_after[j] >= -held;
    diagnostics_.cables.impulse[j] += outcome.impulse[j];
  }
  const CableModes was_taut = taut_;
  for (int j = 0; j < kVehicles; ++j) {
    if (was_taut[j] && !holds[j]) {
      taut_[j] = false;
      record(CableEvent{t, j, CableEventKind::kSlack, 0.0, 0.0, false});
    }
  }
  settle_modes(t, holds, loads);
  project(at_length);
  // The instant's kinetic energy loss (impulses and the projection after
  // them) goes to its first snap; a joint snap's second one says 0.
  double energy_lost = energy_before - kinetic_energy(*model_, x_);
  for (int j = 0; j < kVehicles; ++j) {
    const int i = j == 0 ? cable : 1 - cable;
    if (was_taut[i] || !(i == cable || outcome.impulse[i] > 0.0)) continue;
    record(CableEvent{t, i, CableEventKind::kSnap, outcome.impulse[i], energy_lost, taut_[i]});
    energy_lost = 0.0;
  }
}

void Plant::settle_modes(double t, const CableModes& candidates, const Loads& loads) {
  if (!candidates[0] && !candidates[1]) {
    taut_ = candidates;
    return;
  }
  const CableSystemT<double> system =
      drag_ ? cable_system(*model_, x_, with_drag(x_, loads)) : cable_system(*model_, x_, loads);
  CableLcp problem;
  for (int i = 0; i < kVehicles; ++i) {
    for (int j = 0; j < kVehicles; ++j) problem.K[i][j] = system.M[i][j];
    problem.q[i] = system.b[i];
  }
  problem.takes_part = candidates;
  const std::array<double, kVehicles> tension = solve_cable_lcp(problem);
  for (int i = 0; i < kVehicles; ++i) {
    const bool taut = candidates[i] && tension[i] > 0.0;
    if (taut_[i] && !taut) record(CableEvent{t, i, CableEventKind::kSlack, 0.0, 0.0, false});
    taut_[i] = taut;
  }
}

void Plant::record(const CableEvent& event) {
  CableStep& cables = diagnostics_.cables;
  if (cables.event_count == kMaxCableEvents) {
    diagnostics_.cables_chatter = true;
    return;
  }
  cables.events[static_cast<std::size_t>(cables.event_count++)] = event;
}

}  // namespace barsim
