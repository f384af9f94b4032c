#include "runtime/transport/fastdds/shm_segments.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace barsim::dds::fastdds {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTransportPrefix = "fastrtps_";  ///< segments and ports, each with its <name>_el
constexpr std::string_view kPortPrefix = "fastrtps_port";
constexpr std::string_view kLockSuffix = "_el";
constexpr std::string_view kSharingPrefix = "fast_datasharing_";  ///< fast_datasharing_<guid prefix>_<entity>
constexpr std::string_view kSharingLockPrefix = "barsim_datasharing_";
constexpr std::string_view kSharingLockSuffix = ".lock";

/// Whether path was made more than `seconds` ago: its birth time (statx), which writes through a
/// mapping do not move as they move its modification time; that where the file system has no birth time.
bool older_than(const fs::path& path, double seconds) {
  struct statx st {};
  if (::statx(AT_FDCWD, path.c_str(), 0, STATX_BTIME | STATX_MTIME, &st) != 0) return false;
  const struct statx_timestamp made = (st.stx_mask & STATX_BTIME) != 0 ? st.stx_btime : st.stx_mtime;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  const double age = static_cast<double>(now.tv_sec - made.tv_sec) +
                     static_cast<double>(now.tv_nsec - static_cast<long>(made.tv_nsec)) * 1e-9;
  return age > seconds;
}

/// Runs remove() while holding the lock `lock_file` if nobody else holds it
/// (its owner is dead); true if it did.
template <typename Remove>
bool if_unlocked(const fs::path& lock_file, Remove remove) {
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool dead = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (dead) remove();
  ::close(fd);
  return dead;
}

/// Whether some line of the maps file names `file` (an unlinked one's ends in " (deleted)").
bool maps_file(const fs::path& maps, const std::string& file) {
  std::ifstream in(maps);
  for (std::string line; std::getline(in, line);) {
    const std::size_t at = line.find(file);
    if (at != std::string::npos && at > 0 && line[at - 1] == ' ' &&
        (at + file.size() == line.size() || line.compare(at + file.size(), 10, " (deleted)") == 0)) {
      return true;
    }
  }
  return false;
}

/// A dead listener's port, or a port nobody listens on, that no live process sends to any more.
bool unused_port(const fs::path& port) { return !mapped_by_a_live_process(port); }

int remove_files(const std::vector<fs::path>& paths) {
  int removed = 0;
  for (const fs::path& p : paths) {
    std::error_code error;
    if (fs::remove(p, error)) ++removed;  // gone already: another process removed it
  }
  return removed;
}

}  // namespace

int remove_dead_segments(const fs::path& dir, double min_age_seconds) {
  std::error_code error;
  std::vector<fs::path> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, error)) names.push_back(e.path().filename());
  int removed = 0;
  for (const fs::path& name : names) {
    const std::string n = name.string();
    if (n.starts_with(kTransportPrefix) && n.ends_with(kLockSuffix) && older_than(dir / name, min_age_seconds)) {
      // A segment's or port's lock: the segment or port, its creation mutex (a named semaphore), the lock.
      const std::string base = n.substr(0, n.size() - kLockSuffix.size());
      (void)if_unlocked(dir / name, [&] {
        if (base.starts_with(kPortPrefix) && !unused_port(dir / base)) return;  // its senders still push into it
        removed += remove_files({dir / base, dir / fmt::format("sem.{}_mutex", base), dir / name});
      });
    } else if (n.starts_with(kPortPrefix) && !n.ends_with(kLockSuffix) &&
               !fs::exists(dir / fmt::format("{}{}", n, kLockSuffix), error) &&
               older_than(dir / name, min_age_seconds) && unused_port(dir / name)) {
      // A port nobody listens on (its listener took its lock away when it closed it), kept by the
      // reference count of a process that was killed while it sent to it.
      removed += remove_files({dir / name, dir / fmt::format("sem.{}_mutex", n)});
    } else if (n.starts_with(kSharingLockPrefix) && n.ends_with(kSharingLockSuffix) &&
               older_than(dir / name, min_age_seconds)) {
      const std::string prefix =
          n.substr(kSharingLockPrefix.size(), n.size() - kSharingLockPrefix.size() - kSharingLockSuffix.size());
      const std::string segments = fmt::format("{}{}_", kSharingPrefix, prefix);
      (void)if_unlocked(dir / name, [&] {
        std::vector<fs::path> paths;
        for (const fs::path& other : names) {
          if (other.string().starts_with(segments)) paths.push_back(dir / other);
        }
        paths.push_back(dir / name);
        removed += remove_files(paths);
      });
    }
  }
  return removed;
}

bool mapped_by_a_live_process(const fs::path& file) {
  std::error_code error;
  const std::string name = file.string();
  for (const fs::directory_entry& e : fs::directory_iterator("/proc", error)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") == std::string::npos && maps_file(e.path() / "maps", name)) return true;
  }
  return false;
}

DeadPortReservation::DeadPortReservation(const fs::path& dir) {
  std::error_code error;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, error)) {
    const std::string n = e.path().filename().string();
    if (!n.starts_with(kPortPrefix) || !n.ends_with(kLockSuffix)) continue;
    const int fd = ::open(e.path().c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) continue;
    const fs::path port = dir / n.substr(0, n.size() - kLockSuffix.size());
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0 && mapped_by_a_live_process(port)) {
      locks_.push_back(fd);  // dead (nobody held it) and sent to: held
    } else {
      ::close(fd);  // alive (its listener holds it), or sent to by nobody: the cleanup's
    }
  }
}

DeadPortReservation::~DeadPortReservation() {
  for (const int fd : locks_) ::close(fd);
}

SharingLock::SharingLock(const std::string& guid_prefix, const fs::path& dir)
    : path_(dir / fmt::format("{}{}{}", kSharingLockPrefix, guid_prefix, kSharingLockSuffix)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::error_code error(errno, std::generic_category());
    if (fd_ >= 0) ::close(fd_);
    throw std::runtime_error(fmt::format("cannot lock {} ({}): it marks this process's data-sharing segments alive",
                                         path_.string(), error.message()));
  }
}

SharingLock::~SharingLock() {
  std::error_code error;
  fs::remove(path_, error);
  ::close(fd_);
}

}  // namespace barsim::dds::fastdds
