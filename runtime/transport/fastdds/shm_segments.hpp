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
#pragma once

#include <filesystem>
#include <string>

namespace barsim::dds::fastdds {

/// The directory of Fast DDS's shared memory on Linux.
inline const std::filesystem::path kShmDirectory = "/dev/shm";

/// Removes from `dir` the Fast DDS segments, ports and data-sharing segments
/// whose owner is dead: those whose lock nobody holds, ports without a lock,
/// each made more than `min_age_seconds` ago (a younger one may belong to a
/// process that has not locked it yet: it locks within microseconds). Returns
/// how many files it removed.
int remove_dead_segments(const std::filesystem::path& dir = kShmDirectory, double min_age_seconds = 1.0);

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
