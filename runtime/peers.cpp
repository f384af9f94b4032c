#include "runtime/peers.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace barsim::dds {

std::string role_name(int role, int id) {
  switch (role) {
    case barsim_msg_ROLE_PLANT:
      return "plant";
    case barsim_msg_ROLE_AGENT:
      return fmt::format("agent {}", id);
    case barsim_msg_ROLE_SUPERVISOR:
      return "supervisor";
    case barsim_msg_ROLE_RECORDER:
      return "recorder";
    case barsim_msg_ROLE_LAUNCHER:
      return "launcher";
  }
  return fmt::format("role {} id {}", role, id);
}

namespace {

bool terminal(int phase) {
  return phase == barsim_msg_PHASE_DONE || phase == barsim_msg_PHASE_FAILED || phase == barsim_msg_PHASE_STOPPED ||
         phase == barsim_msg_PHASE_INTERRUPTED;
}

bool live(int phase) { return !terminal(phase) && phase != kPhaseLost; }

}  // namespace

PeerTable::PeerTable(LossRule rule, std::function<PeerClock::time_point()> clock)
    : rule_(std::move(rule)), clock_(std::move(clock)) {}

void PeerTable::update(const barsim_msg_Status& s, const dds_sample_info_t& info) {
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
  if (info.instance_state == DDS_IST_ALIVE || it == peers_.end() || it->second.incarnation != s.incarnation) return;
  if (it->second.gone) return;
  it->second.gone = true;
  it->second.lost_at = clock_();
  if (!terminal(it->second.phase)) it->second.phase = kPhaseLost;
}

const PeerStatus* PeerTable::find(int role, int id) const {
  const auto it = peers_.find({role, id});
  return it == peers_.end() ? nullptr : &it->second;
}

bool PeerTable::in_phase(int role, int id, std::initializer_list<int> phases) const {
  const PeerStatus* p = find(role, id);
  if (p == nullptr) return false;
  for (int phase : phases) {
    if (p->phase == phase) return true;
  }
  return false;
}

bool PeerTable::finished(int role, int id) const {
  const PeerStatus* p = find(role, id);
  return p != nullptr && terminal(p->phase);
}

bool PeerTable::gone(int role, int id) const {
  const PeerStatus* p = find(role, id);
  return p != nullptr && p->gone;
}

std::optional<std::string> PeerTable::failure() const {
  for (const auto& [key, p] : peers_) {
    const std::string who = role_name(key.first, key.second);
    if (p.phase == barsim_msg_PHASE_FAILED) return fmt::format("{} failed: {}", who, p.message);
    if (p.phase == barsim_msg_PHASE_STOPPED) return fmt::format("{} stopped the run: {}", who, p.message);
  }
  return std::nullopt;
}

std::optional<std::string> PeerTable::interruption() const {
  // A process that stopped because another one was interrupted says so; the
  // one a signal reached is named, whichever status arrived first.
  std::optional<std::string> followed;
  for (const auto& [key, p] : peers_) {
    if (p.phase != barsim_msg_PHASE_INTERRUPTED) continue;
    const std::string what = fmt::format("the {} was interrupted", role_name(key.first, key.second));
    if (p.message.find(kStoppingBecause) == std::string::npos) return what;
    if (!followed) followed = what;
  }
  return followed;
}

void PeerTable::throw_if_ended(const std::string& who) const {
  if (const auto interrupted = interruption()) {
    throw Interrupted(fmt::format("{}: {} {}", who, kStoppingBecause, *interrupted));
  }
  if (const auto failed = failure()) throw std::runtime_error(fmt::format("{}: {} {}", who, kStoppingBecause, *failed));
}

std::optional<std::string> PeerTable::lost(std::initializer_list<int> roles) const {
  for (const auto& [key, p] : peers_) {
    if (p.phase != kPhaseLost || std::find(roles.begin(), roles.end(), key.first) == roles.end()) continue;
    const LossReview review = rule_ ? rule_(p.lost_at) : LossReview{p.lost_at, ""};
    if (clock_() < review.stands_from) continue;  // it may still come back
    return fmt::format("the {} ({}) is gone: its liveliness lapsed{}", role_name(key.first, key.second), p.origin,
                       review.note);
  }
  return std::nullopt;
}

bool PeerTable::lapsed(int role, int id) const { return in_phase(role, id, {kPhaseLost}); }

}  // namespace barsim::dds
