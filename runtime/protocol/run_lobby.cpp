#include "runtime/protocol/run_lobby.hpp"

#include <fmt/format.h>

#include <tuple>

namespace barsim::dds {

bool DiscoveryWait::settled(std::int32_t matched, std::int32_t heard) {
  if (std::make_pair(matched, heard) != last_) {
    last_ = {matched, heard};
    quiet_.restart();
    silent_.restart();
  }
  return quiet_.expired() && (heard >= matched || silent_.expired());
}

void RunLobby::update(const RunAnnouncement& run, const SampleInfo& info) {
  const auto key = std::make_pair(run.run_id, run.incarnation);  // both key fields, set on an instance change too
  if (info.valid_data && info.alive) {
    runs_.insert_or_assign(key, run);
  } else if (!info.alive) {
    runs_.erase(key);  // its supervisor left or died
  }
}

std::optional<RunAnnouncement> RunLobby::holder(const std::string& run_id) const {
  std::optional<RunAnnouncement> first;
  for (auto it = runs_.lower_bound({run_id, 0}); it != runs_.end() && it->first.first == run_id; ++it) {
    const RunAnnouncement& r = it->second;
    if (!first || std::tie(r.announced_ns, r.incarnation) < std::tie(first->announced_ns, first->incarnation)) {
      first = r;
    }
  }
  return first;
}

std::vector<RunAnnouncement> RunLobby::holders() const {
  std::vector<RunAnnouncement> out;
  for (const auto& [key, run] : runs_) {
    if (out.empty() || out.back().run_id != key.first) out.push_back(*holder(key.first));
  }
  return out;
}

namespace {

/// The live process that holds (role, id), if one does.
const PeerStatus* live_holder(const PeerTable& peers, Role role, int id, std::uint32_t incarnation) {
  const PeerStatus* p = peers.find(role, id);
  if (p == nullptr || p->incarnation == incarnation || p->phase == Phase::kLost || peers.gone(role, id)) return nullptr;
  return p;
}

std::string phase_and_step(const PeerStatus& p) { return fmt::format("{} at step {}", phase_name(p.phase), p.step); }

const std::string kAnotherRunId = "give this process another --run-id";

/// Stepping (or paused while stepping).
bool under_way(Phase phase) { return phase == Phase::kRunning || phase == Phase::kPaused; }

/// A run whose plant said its last word, to a process of another incarnation.
std::optional<Claim> ended(const Newcomer& n, const PeerTable& peers) {
  const PeerStatus* plant = peers.find(Role::kPlant, 0);
  if (plant == nullptr || plant->incarnation == n.incarnation || !terminal(plant->phase)) return std::nullopt;
  return Claim{Claim::Outcome::kEnded, fmt::format("its plant {} at step {}", phase_name(plant->phase), plant->step),
               "nothing is left to do in it"};
}

Claim supervisor_claim(const Newcomer& n, const std::optional<RunAnnouncement>& holder, const PeerTable& peers) {
  using Outcome = Claim::Outcome;
  const std::string advice = "a run has one supervisor: " + kAnotherRunId + ", or none for a new run";
  if (holder && holder->incarnation != n.incarnation) {
    return {Outcome::kTaken,
            fmt::format("its supervisor is {} (scenario \"{}\")", holder->supervisor, holder->scenario), advice};
  }
  if (const PeerStatus* s = live_holder(peers, Role::kSupervisor, 0, n.incarnation)) {
    return {Outcome::kTaken, fmt::format("its supervisor is {} ({})", s->origin, phase_and_step(*s)), advice};
  }
  if (std::optional<Claim> over = ended(n, peers)) return *over;
  // Before this supervisor announces the run, nobody can have heard it: a
  // plant or recorder past its start heard another supervisor's announcement.
  for (const Role role : {Role::kPlant, Role::kRecorder}) {
    const PeerStatus* p = live_holder(peers, role, 0, n.incarnation);
    if (p == nullptr || p->phase == Phase::kStarting) continue;
    return {Outcome::kTaken,
            fmt::format("its {} is {} ({}), which heard another supervisor's announcement", role_name(role, 0),
                        p->origin, phase_and_step(*p)),
            advice};
  }
  return {};
}

}  // namespace

std::string taken_message(const std::string& who, const std::string& run_id, int domain, const Claim& c) {
  return fmt::format("{}: run {} on domain {} is taken: {}; this process takes no part ({})", who, run_id, domain,
                     c.why, c.advice);
}

void PlaceWatch::update(const StatusMessage& status, const SampleInfo& info) {
  if (status.role != role_ || status.id != id_ || status.incarnation == incarnation_) return;
  if (info.alive && info.valid_data) {
    rivals_.insert_or_assign(status.incarnation, status);
  } else if (!info.alive) {
    rivals_.erase(status.incarnation);
  }
}

std::optional<Claim> PlaceWatch::lost_to() const {
  if (role_ == Role::kAgent || role_ == Role::kLauncher || !(own_ == Phase::kStarting || own_ == Phase::kReady)) {
    return std::nullopt;
  }
  for (const auto& [incarnation, s] : rivals_) {
    if (!under_way(s.phase)) continue;
    const std::string role = role_name(role_, id_);
    return Claim{Claim::Outcome::kTaken,
                 fmt::format("its {} is {} ({} at step {})", role, s.origin, phase_name(s.phase), s.step),
                 fmt::format("a run has one {}: {}", role, kAnotherRunId)};
  }
  return std::nullopt;
}

Claim claim(const Newcomer& n, const std::optional<RunAnnouncement>& holder, const PeerTable& peers) {
  using Outcome = Claim::Outcome;
  if (n.role == Role::kSupervisor) return supervisor_claim(n, holder, peers);
  if (holder && holder->scenario_digest != n.scenario_digest) {  // the words of check_run_info (node.hpp)
    return {Outcome::kMismatch,
            fmt::format("the supervisor of run {} ({}) runs scenario digest = {}, but this process has scenario digest "
                        "= {}",
                        holder->run_id, holder->supervisor, holder->scenario_digest, n.scenario_digest),
            "start every process with the same scenario and options"};
  }
  if (std::optional<Claim> over = ended(n, peers)) return *over;
  const PeerStatus* p = live_holder(peers, n.role, n.id, n.incarnation);
  if (p == nullptr) return {};
  if (n.role == Role::kAgent) {
    return {Outcome::kWait, fmt::format("its vehicle {} is flown by agent {}", n.id, p->origin),
            "a vehicle has one agent; another takes it over once the one flying it is lost"};
  }
  return {Outcome::kTaken, fmt::format("its {} is {} ({})", role_name(n.role, n.id), p->origin, phase_and_step(*p)),
          fmt::format("a run has one {}: {}", role_name(n.role, n.id), kAnotherRunId)};
}

}  // namespace barsim::dds
