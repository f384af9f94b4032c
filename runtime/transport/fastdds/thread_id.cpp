// WriterProxy::get_thread_id() of Fast DDS 2.9, defined once more in barsim's
// programs so that Fast DDS calls it without a system call
// (docs/performance.md, "Fast DDS per step").
//
// Debian builds libfastrtps without NDEBUG, so the assertions of its reliable
// readers' WriterProxy are on: each of its methods first checks that the
// calling thread holds the reader's mutex, `get_mutex_owner() ==
// get_thread_id()`, and get_thread_id() is `syscall(__NR_gettid)`. That is
// three to six system calls for every sample a reliable reader receives,
// about a quarter of a lockstep plant's time on Fast DDS (measured with
// perf on the two-core VM: a system call costs about 1 us there). The
// function is exported and called through the library's PLT, so the first
// definition in the process's symbol scope is the one it calls: this one,
// in the program (or the bridge kit's library, which comes before
// libfastrtps). It answers the same, the calling thread's id, kept per
// thread; a child made by fork() asks the kernel again.
//
// Defined only for the Fast DDS it was measured on (2.9); with another the
// library's own stays. tests/unit/runtime/fastdds/test_thread_id.cpp checks
// that Fast DDS's calls land here.

#include <fastrtps/config.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>

#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR == 9

namespace {

/// Counts the fork()s this process came from, so that a thread's id kept
/// before one is not taken for the child's.
std::atomic<unsigned> forks{0};

[[maybe_unused]] const int registered =
    pthread_atfork(nullptr, nullptr, [] { forks.fetch_add(1, std::memory_order_relaxed); });

}  // namespace

// `int eprosima::fastrtps::rtps::WriterProxy::get_thread_id() const` (src/cpp/rtps/reader/WriterProxy.cpp),
// whose class is not in Fast DDS's installed headers: defined by its mangled name; `this` is unused.
extern "C" int barsim_writer_proxy_thread_id(const void* writer_proxy) __asm__(
    "_ZNK8eprosima8fastrtps4rtps11WriterProxy13get_thread_idEv");

extern "C" __attribute__((visibility("default"))) int barsim_writer_proxy_thread_id(const void*) {
  struct Kept {
    unsigned forks = ~0u;
    int id = 0;
  };
  thread_local Kept kept;
  const unsigned now = forks.load(std::memory_order_relaxed);
  if (kept.forks != now) kept = {now, static_cast<int>(gettid())};
  return kept.id;
}

#endif
