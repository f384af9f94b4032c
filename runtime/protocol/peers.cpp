#include "runtime/protocol/peers.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace barsim::dds {

std::string role_name(Role role, int id) {
  switch (role) {
    case Role::kPlant:
      return "plant";
    case Role::kAgent:
      return fmt::format("agent {}", id);
    case Role::kSupervisor:
      return "supervisor";
    case Role::kRecorder:
      return "recorder";
    case Role::kLauncher:
      return "launcher";
  }
  return fmt::format("role {} id {}", static_cast<int>(role), id);
}

namespace {

bool live(Phase phase) { return !terminal(phase) && phase != Phase::kLost; }

}  // namespace

PeerTable::PeerTable(LossRule rule, std::function<PeerClock::time_point()> clock)
    : rule_(std::move(rule)), clock_(std::move(clock)) {}

void PeerTable::update(const StatusMessage& s, const SampleInfo& info) {
  // Each process has its own status instance (the key holds its incarnation);
  // the table follows the first live process for each role and id.
  auto it = peers_.find({s.role, s.id});
  if (info.valid_data) {
    const bool taken = it != peers_.end() && it->second.incarnation != s.incarnation && live(it->second.phase);
    if (taken) return;  // a second process for a role in use: ignored (the plant refuses a second agent by name)
    it = peers_.insert_or_assign({s.role, s.id}, PeerStatus{s.phase, s.step, s.incarnation, s.origin, s.message}).first;
  }
  // The instance went not-alive: as its own sample, or on a status sample
  // still unread when the process left.
  if (info.alive || it == peers_.end() || it->second.incarnation != s.incarnation) return;
  if (it->second.gone) return;
  it->second.gone = true;
  it->second.lost_at = clock_();
  if (!terminal(it->second.phase)) it->second.phase = Phase::kLost;
}

const PeerStatus* PeerTable::find(Role role, int id) const {
  const auto it = peers_.find({role, id});
  return it == peers_.end() ? nullptr : &it->second;
}

bool PeerTable::in_phase(Role role, int id, std::initializer_list<Phase> phases) const {
  const PeerStatus* p = find(role, id);
  if (p == nullptr) return false;
  for (Phase phase : phases) {
    if (p->phase == phase) return true;
  }
  return false;
}

bool PeerTable::finished(Role role, int id) const {
  const PeerStatus* p = find(role, id);
  return p != nullptr && terminal(p->phase);
}

bool PeerTable::stands(const PeerStatus& p) const { return clock_() >= review(p).stands_from; }

LossReview PeerTable::review(const PeerStatus& p) const { return rule_ ? rule_(p.lost_at) : LossReview{p.lost_at, ""}; }

bool PeerTable::left(const PeerStatus& p) const {
  // A process that finished and then went has left; one whose lease lapsed
  // may be alive (this process was frozen) until the rule lets its loss
  // stand, even one that had finished: it may be waiting for our word.
  return p.gone && (stands(p) || (terminal(p.phase) && !review(p).after_own_freeze));
}

bool PeerTable::gone(Role role, int id) const {
  const PeerStatus* p = find(role, id);
  return p != nullptr && left(*p);
}

bool PeerTable::anyone_present() const {
  return std::any_of(peers_.begin(), peers_.end(), [&](const auto& entry) { return !left(entry.second); });
}

bool PeerTable::anyone_present_but(Role role, int id) const {
  return std::any_of(peers_.begin(), peers_.end(), [&](const auto& entry) {
    return entry.first != std::pair{role, id} && !left(entry.second);
  });
}

std::optional<std::string> PeerTable::failure() const {
  for (const auto& [key, p] : peers_) {
    const std::string who = role_name(key.first, key.second);
    if (p.phase == Phase::kFailed) return fmt::format("{} failed: {}", who, p.message);
    if (p.phase == Phase::kStopped) return fmt::format("{} stopped the run: {}", who, p.message);
  }
  return std::nullopt;
}

std::optional<std::string> PeerTable::interruption() const {
  // A process that stopped because another one was interrupted says so
  // ("... stopping because the agent 1 was interrupted"); the one a signal
  // reached is named, whichever status arrived first: its own, or the last
  // link of a follower's.
  std::optional<std::string> followed;
  for (const auto& [key, p] : peers_) {
    if (p.phase != Phase::kInterrupted) continue;
    const std::size_t because = p.message.rfind(kStoppingBecause);
    if (because == std::string::npos) return fmt::format("the {} was interrupted", role_name(key.first, key.second));
    if (!followed) followed = p.message.substr(because + kStoppingBecause.size() + 1);
  }
  return followed;
}

void PeerTable::throw_if_ended(const std::string& who) const {
  if (const auto interrupted = interruption()) {
    throw Interrupted(fmt::format("{}: {} {}", who, kStoppingBecause, *interrupted));
  }
  if (const auto failed = failure()) throw std::runtime_error(fmt::format("{}: {} {}", who, kStoppingBecause, *failed));
}

std::optional<std::string> PeerTable::lost(std::initializer_list<Role> roles) const {
  for (const auto& [key, p] : peers_) {
    if (p.phase != Phase::kLost || std::find(roles.begin(), roles.end(), key.first) == roles.end()) continue;
    if (!stands(p)) continue;  // it may still come back
    return fmt::format("the {} ({}) is gone: its liveliness lapsed{}", role_name(key.first, key.second), p.origin,
                       review(p).note);
  }
  return std::nullopt;
}

bool PeerTable::lapsed(Role role, int id) const { return in_phase(role, id, {Phase::kLost}); }

}  // namespace barsim::dds
