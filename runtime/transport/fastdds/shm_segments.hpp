// What Fast DDS leaves in /dev/shm when a process dies without deleting its
// participant (SIGKILL, a crash), and its removal (docs/runtime.md, "Shared
// memory"). Fast DDS 2.9 removes a process's shared memory when the process
// deletes its participant, but not after a SIGKILL: its transport segment
// (fastrtps_<id>) and every port it listened on or sent to (fastrtps_port<N>,
// whose reference count it never gave back) stay, and so do the data-sharing
// segments of its endpoints (fast_datasharing_<guid prefix>_<entity>); a
// later participant does not remove them. Fast DDS holds an exclusive flock on
// <name>_el for as long as a segment's owner or a port's listener lives; for
// data sharing, which has no such lock, each barsim process holds one of its
// own (SharingLock). A lock nobody holds is a dead owner's, and a port
// without its lock is one nobody listens on any more (its last listener
// removed the lock when it closed the port, which a killed sender's reference
// kept).
//
// A dead listener's port is removed only once no live process maps it. Fast
// DDS 2.9 keeps its mapping of a port it sent to until it exits and pushes
// into it for any listener of that number; it reopens the port only when its
// watchdog saw the listener stop while waiting, not when the listener died
// while it was handling a message. A replacement that took the number would
// get a new port (Fast DDS resets a dead one on opening it; a removed one is
// made anew) that those senders never write to: a killed agent's replacement
// did not hear the recorder. So a participant is made under a
// DeadPortReservation, which holds the locks of the dead ports still mapped,
// and Fast DDS takes the next free number (later Fast DDS releases close the
// same hole by marking a dead port not ok before they remove it; 2.9 does not).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace barsim::dds::fastdds {

/// The directory of Fast DDS's shared memory on Linux.
inline const std::filesystem::path kShmDirectory = "/dev/shm";

/// Removes from `dir` the Fast DDS segments, ports and data-sharing segments
/// whose owner is dead: those whose lock nobody holds, ports without a lock,
/// each made more than `min_age_seconds` ago (a younger one may belong to a
/// process that has not locked it yet: it locks within microseconds). Returns
/// how many files it removed.
int remove_dead_segments(const std::filesystem::path& dir = kShmDirectory, double min_age_seconds = 1.0);

/// Whether a process this one can see maps `file` (/proc/<pid>/maps, which it
/// may read for its own user's processes, or for all as root). In a container
/// with a PID namespace of its own, the processes of the others are not seen
/// (docs/docker.md, "Shared memory").
bool mapped_by_a_live_process(const std::filesystem::path& file);

/// Holds, for as long as it lives, the lock of every port in `dir` whose
/// listener is dead and that a live process still maps: Fast DDS's opening
/// of such a port as a listener then fails, and a participant made meanwhile
/// takes the next port number.
class DeadPortReservation {
 public:
  explicit DeadPortReservation(const std::filesystem::path& dir = kShmDirectory);
  ~DeadPortReservation();
  DeadPortReservation(const DeadPortReservation&) = delete;
  DeadPortReservation& operator=(const DeadPortReservation&) = delete;

  /// How many ports it holds.
  std::size_t ports() const { return locks_.size(); }

 private:
  std::vector<int> locks_;  ///< the ports' <name>_el, locked
};

/// The lock that marks a process's data-sharing segments as alive:
/// <dir>/barsim_datasharing_<guid prefix>.lock, locked (flock) from before the
/// participant makes an endpoint until it is deleted.
class SharingLock {
 public:
  /// guid_prefix as Fast DDS prints it ("01.0f.7f.01...."), the prefix of the
  /// participant's data-sharing segments' names.
  explicit SharingLock(const std::string& guid_prefix, const std::filesystem::path& dir = kShmDirectory);
  ~SharingLock();
  SharingLock(const SharingLock&) = delete;
  SharingLock& operator=(const SharingLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace barsim::dds::fastdds
