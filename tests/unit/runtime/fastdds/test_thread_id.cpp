// Fast DDS's reliable readers ask barsim's WriterProxy::get_thread_id()
// (runtime/transport/fastdds/thread_id.cpp), not the library's own (a system
// call each time): the process's symbol scope resolves the name to the
// program's definition, which Fast DDS's calls through its PLT take, and it
// answers what the kernel would, on every thread and in a forked child.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fastrtps/config.h>
#include <thread>

extern "C" int barsim_writer_proxy_thread_id(const void* writer_proxy) __asm__(
    "_ZNK8eprosima8fastrtps4rtps11WriterProxy13get_thread_idEv");

namespace {

constexpr const char* kSymbol = "_ZNK8eprosima8fastrtps4rtps11WriterProxy13get_thread_idEv";

static_assert(FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR == 9,
              "thread_id.cpp is defined for Fast DDS 2.9 only: measure it again on another and update both");

TEST(WriterProxyThreadId, TheProcesssScopeResolvesFastDdssNameToBarsimsDefinition) {
  void* fastdds = dlopen("libfastrtps.so.2.9", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(fastdds, nullptr) << "libfastrtps is not loaded: " << dlerror();
  void* its_own = dlsym(fastdds, kSymbol);  // the library's own definition (its dependency order)
  void* resolved = dlsym(RTLD_DEFAULT, kSymbol);
  dlclose(fastdds);
  ASSERT_NE(its_own, nullptr);
  EXPECT_EQ(resolved, reinterpret_cast<void*>(&barsim_writer_proxy_thread_id));
  EXPECT_NE(resolved, its_own);
}

TEST(WriterProxyThreadId, AnswersTheCallingThreadsIdOnEveryThread) {
  EXPECT_EQ(barsim_writer_proxy_thread_id(nullptr), gettid());
  EXPECT_EQ(barsim_writer_proxy_thread_id(nullptr), gettid());  // kept
  int other = 0;
  int other_kernel = -1;
  std::thread([&] {
    other = barsim_writer_proxy_thread_id(nullptr);
    other_kernel = gettid();
  }).join();
  EXPECT_EQ(other, other_kernel);
  EXPECT_NE(other, gettid());
}

TEST(WriterProxyThreadId, AForkedChildAnswersItsOwnIdNotItsParents) {
  ASSERT_EQ(barsim_writer_proxy_thread_id(nullptr), gettid());  // kept before the fork
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(barsim_writer_proxy_thread_id(nullptr) == gettid() ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child answered its parent's thread id";
}

}  // namespace
