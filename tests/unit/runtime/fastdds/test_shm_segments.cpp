// What a dead Fast DDS process leaves in /dev/shm is removed, and nothing of
// a live one: a segment or port whose <name>_el lock someone holds, and the
// data-sharing segments of a process holding its SharingLock, stay. In a
// directory of the test's own, with files named as Fast DDS names them.
#include "runtime/transport/fastdds/shm_segments.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>

#include <fstream>
#include <set>

namespace barsim::dds::fastdds {
namespace {

namespace fs = std::filesystem;

class ShmSegmentsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/barsim-shm-segments-XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { fs::remove_all(dir_); }

  void touch(const std::string& name) const { std::ofstream(dir_ / name).put('x'); }
  /// Holds an exclusive flock on name as its owner does; -1 when it cannot.
  int lock(const std::string& name) const {
    const int fd = ::open((dir_ / name).c_str(), O_RDWR);
    if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return -1;
    }
    return fd;
  }
  /// Maps name as a process sending to it does (Fast DDS maps a port it sends to); nullptr when it cannot.
  void* map(const std::string& name) const {
    const int fd = ::open((dir_ / name).c_str(), O_RDWR);
    if (fd < 0) return nullptr;
    void* at = ::mmap(nullptr, 1, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ::close(fd);
    return at == MAP_FAILED ? nullptr : at;
  }
  std::set<std::string> files() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  fs::path dir_;
};

TEST_F(ShmSegmentsTest, ADeadOwnersSegmentAndPortGoWithTheirLocksAndMutex) {
  for (const char* name : {"fastrtps_0123abcd", "fastrtps_0123abcd_el", "fastrtps_port7411", "fastrtps_port7411_el",
                           "sem.fastrtps_port7411_mutex"}) {
    touch(name);
  }
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 5);
  EXPECT_TRUE(files().empty());
}

TEST_F(ShmSegmentsTest, ALiveOwnersSegmentAndPortStay) {
  for (const char* name : {"fastrtps_0123abcd", "fastrtps_0123abcd_el", "fastrtps_port7411", "fastrtps_port7411_el",
                           "sem.fastrtps_port7411_mutex"}) {
    touch(name);
  }
  const int segment = lock("fastrtps_0123abcd_el");
  const int port = lock("fastrtps_port7411_el");
  ASSERT_GE(segment, 0);
  ASSERT_GE(port, 0);
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 0);
  EXPECT_EQ(files().size(), 5u);
  ::close(port);  // the port's listener exits; the segment's owner lives on
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 3);
  EXPECT_EQ(files(), (std::set<std::string>{"fastrtps_0123abcd", "fastrtps_0123abcd_el"}));
  ::close(segment);
}

TEST_F(ShmSegmentsTest, APortNobodyListensOnGoesWithItsMutex) {
  touch("fastrtps_port7413");
  touch("sem.fastrtps_port7413_mutex");
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 2);
  EXPECT_TRUE(files().empty());
}

// Fast DDS 2.9 keeps its mapping of a port it sent to until it exits, and
// pushes into it for a listener of that number; a new listener of a port
// whose file was removed (or which Fast DDS found dead and reset) makes a new
// one, which such a sender never sees: the port of a killed process is removed
// only once no live process maps it.
TEST_F(ShmSegmentsTest, ADeadPortALiveProcessStillSendsToStaysUntilItStops) {
  for (const char* name : {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",
                           "fastrtps_port7413", "sem.fastrtps_port7413_mutex"}) {
    touch(name);
  }
  void* dead_listeners = map("fastrtps_port7411");
  void* nobody_listens = map("fastrtps_port7413");
  ASSERT_NE(dead_listeners, nullptr);
  ASSERT_NE(nobody_listens, nullptr);
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 0);
  EXPECT_EQ(files().size(), 5u);
  ::munmap(dead_listeners, 1);  // the sender exits
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 3);
  EXPECT_EQ(files(), (std::set<std::string>{"fastrtps_port7413", "sem.fastrtps_port7413_mutex"}));
  ::munmap(nobody_listens, 1);
  EXPECT_EQ(remove_dead_segments(dir_, 0.0), 2);
  EXPECT_TRUE(files().empty());
}

// A participant made while such a port stays must not listen on its number:
// Fast DDS would reset the port under its senders. The reservation holds the
// port's lock, which makes Fast DDS take the next number.
TEST_F(ShmSegmentsTest, AReservationHoldsTheDeadPortsLiveProcessesStillSendTo) {
  for (const char* name : {"fastrtps_port7411", "fastrtps_port7411_el", "fastrtps_port7415", "fastrtps_port7415_el",
                           "fastrtps_port7417", "fastrtps_port7417_el"}) {
    touch(name);
  }
  void* sent_to = map("fastrtps_port7411");  // dead, and sent to
  ASSERT_NE(sent_to, nullptr);
  const int live = lock("fastrtps_port7417_el");  // its listener lives
  ASSERT_GE(live, 0);
  {
    const DeadPortReservation reserved(dir_);
    EXPECT_EQ(reserved.ports(), 1u);
    EXPECT_EQ(lock("fastrtps_port7411_el"), -1);      // a participant made now cannot listen on it
    const int unsent = lock("fastrtps_port7415_el");  // dead and sent to by nobody: free (and removable)
    EXPECT_GE(unsent, 0);
    ::close(unsent);
  }
  const int after = lock("fastrtps_port7411_el");
  EXPECT_GE(after, 0);
  ::close(after);
  ::close(live);
  ::munmap(sent_to, 1);
}

TEST_F(ShmSegmentsTest, ALockYoungerThanTheMinimumAgeIsLeftForLater) {
  touch("fastrtps_0123abcd");
  touch("fastrtps_0123abcd_el");
  touch("fastrtps_port7413");
  EXPECT_EQ(remove_dead_segments(dir_, 60.0), 0);
  EXPECT_EQ(files().size(), 3u);
}

TEST_F(ShmSegmentsTest, DataSharingSegmentsLiveWithTheirProcesssLock) {
  const std::string alive = "01.0f.7f.01.5a.0d.b8.0a.00.00.00.00";
  const std::string dead = "01.0f.7f.01.5b.0d.0c.a3.00.00.00.00";
  touch("fast_datasharing_" + alive + "_0.0.4.3");
  touch("fast_datasharing_" + dead + "_0.0.8.4");
  touch("fast_datasharing_" + dead + "_0.0.9.4");
  touch("barsim_datasharing_" + dead + ".lock");  // its process was killed: nobody holds it
  {
    const SharingLock held(alive, dir_);
    EXPECT_EQ(remove_dead_segments(dir_, 0.0), 3);
    EXPECT_EQ(files(), (std::set<std::string>{"fast_datasharing_" + alive + "_0.0.4.3",
                                              "barsim_datasharing_" + alive + ".lock"}));
  }
  EXPECT_EQ(files(), std::set<std::string>{"fast_datasharing_" + alive + "_0.0.4.3"});  // its lock went with it
}

TEST_F(ShmSegmentsTest, ALockHeldElsewhereIsRefusedNamingIt) {
  const SharingLock held("01.0f", dir_);
  EXPECT_THROW(
      {
        try {
          const SharingLock again("01.0f", dir_);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("barsim_datasharing_01.0f.lock"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace barsim::dds::fastdds
