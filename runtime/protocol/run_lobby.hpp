// Who holds which run id on a domain, and whether a process may take its
// place in a run: the protocol of docs/runtime.md ("Runs and their
// identity") without the middleware.
//
// Every supervisor announces its run in the lobby (barsim/run), one
// announcement per supervisor, keyed by run id and incarnation. The first
// to announce a run id holds it; a second supervisor with the same id is a
// newcomer and refuses. Each other process takes one place in a run (the
// plant, the recorder, vehicle N's agent): it refuses a run whose holder
// runs another scenario, and a place a live process holds, except that an
// agent waits (two leases) for an agent that may be dead to be noticed so.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/peers.hpp"
#include "runtime/protocol/watchdog.hpp"

namespace barsim::dds {

/// When what discovery has found of a domain or a run may be believed:
/// once nothing new has been matched or heard for `quiet` seconds, and every
/// writer matched has been heard from or stayed silent for `silent` seconds
/// (a process that says nothing, a tool or one that hangs, holds no place).
/// Discovery is not instantaneous: a CI run once saw a plant take the first
/// of two runs before it had discovered the second supervisor.
class DiscoveryWait {
 public:
  explicit DiscoveryWait(double quiet = 0.5, double silent = 1.5) : quiet_(quiet), silent_(silent) {}
  /// The writers matched and heard from now; true once they may be believed.
  bool settled(std::int32_t matched, std::int32_t heard);

 private:
  Watchdog quiet_;
  Watchdog silent_;
  std::pair<std::int32_t, std::int32_t> last_{-1, -1};
};

/// The live announcements of the runs on a domain.
class RunLobby {
 public:
  /// An announcement, or its instance going not-alive (its supervisor left).
  void update(const RunAnnouncement& run, const SampleInfo& info);
  /// How many announcements are live (one per supervisor heard).
  std::size_t announcements() const { return runs_.size(); }
  /// The holder of each run id announced, in the order of the ids.
  std::vector<RunAnnouncement> holders() const;
  /// The announcement that holds run_id: the first announced (the lower
  /// incarnation if two came at the same time), if any.
  std::optional<RunAnnouncement> holder(const std::string& run_id) const;

 private:
  std::map<std::pair<std::string, std::uint32_t>, RunAnnouncement> runs_;  ///< by run id and incarnation
};

/// A process asking for its place in a run.
struct Newcomer {
  Role role = Role::kPlant;
  int id = 0;                     ///< the vehicle of an agent
  std::uint32_t incarnation = 0;  ///< its own
  std::string scenario_digest;    ///< of its scenario file
};

struct Claim {
  enum class Outcome {
    kFree,      ///< the place is its
    kWait,      ///< an agent flies its vehicle, perhaps dead: wait for its lease
    kTaken,     ///< refuse: why says who holds it
    kMismatch,  ///< refuse: the run's supervisor runs another scenario, as why says
    kEnded,     ///< refuse: the run is over (its plant said its last word), as why says
  } outcome = Outcome::kFree;
  std::string why;     ///< "its plant is 4312@host (running at step 812)"
  std::string advice;  ///< what to do instead ("a run has one plant: give this one another --run-id")
};

/// Whether the newcomer may take its place in the run that `holder`
/// announced (if one did), given what it heard on the run's status topic.
/// A supervisor also refuses a run whose plant or recorder is past its
/// start: discovery has no order, so they may be heard before the
/// supervisor whose announcement they heard.
Claim claim(const Newcomer& newcomer, const std::optional<RunAnnouncement>& holder, const PeerTable& peers);

/// After its claim, a plant, recorder or supervisor watches for another live
/// process of its place in its run: discovery has no order, so the claim
/// may have found the place free before hearing the process that holds it.
/// Once this process has said something in the run and while it has not
/// started (starting or ready), one that is under way (running or paused)
/// holds the place and this one leaves. An
/// agent's rivals are the plant's business (vehicle_roster.hpp).
class PlaceWatch {
 public:
  PlaceWatch(Role role, int id, std::uint32_t incarnation) : role_(role), id_(id), incarnation_(incarnation) {}
  /// A status sample heard in the run.
  void update(const StatusMessage& status, const SampleInfo& info);
  /// The phase this process last published.
  void published(Phase phase) { own_ = phase; }
  /// The refusal this process now owes, if another holds its place.
  std::optional<Claim> lost_to() const;

 private:
  Role role_;
  int id_;
  std::uint32_t incarnation_;
  std::optional<Phase> own_;  ///< none until this process says something in the run (its claim decides until then)
  std::map<std::uint32_t, StatusMessage> rivals_;  ///< by incarnation: live, of this role and id
};

/// "plant: run x on domain 7 is taken: <why>; this process takes no part (<advice>)".
std::string taken_message(const std::string& who, const std::string& run_id, int domain, const Claim& c);

}  // namespace barsim::dds
