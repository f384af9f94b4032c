#include "tools/barsim/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace barsim::cli {
namespace {

constexpr size_t kTailLines = 20;

void check_posix(int rc, const std::string& what) {
  if (rc != 0) throw std::runtime_error(fmt::format("{}: {}", what, std::strerror(rc)));
}

}  // namespace

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv, const std::filesystem::path& log)
    : name_(std::move(name)), log_(log) {
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attributes);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawn(&pid_, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  close(pipe_fds[1]);
  if (rc != 0) {
    close(pipe_fds[0]);
    check_posix(rc, fmt::format("start {} ({})", name_, argv[0]));
  }
  fd_ = pipe_fds[0];
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !poll_exit()) {  // never leave a child behind
    kill(pid_, SIGKILL);
    wait();
  }
  if (fd_ >= 0) close(fd_);
}

void ChildProcess::drain(const std::function<void(const std::string&, const std::string&)>& sink) {
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fd_, buffer, sizeof buffer);
    if (n <= 0) break;
    log_.write(buffer, n);
    partial_.append(buffer, static_cast<size_t>(n));
    size_t end;
    while ((end = partial_.find('\n')) != std::string::npos) {
      std::string line = partial_.substr(0, end);
      partial_.erase(0, end + 1);
      tail_.push_back(line);
      if (tail_.size() > kTailLines) tail_.pop_front();
      sink(name_, line);
    }
  }
  log_.flush();
}

namespace {

int exit_status(int raw) { return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw); }

}  // namespace

std::optional<int> ChildProcess::poll_exit() {
  if (status_) return status_;
  int raw = 0;
  rusage usage{};
  if (wait4(pid_, &raw, WNOHANG, &usage) == pid_) ended(raw, usage);
  return status_;
}

int ChildProcess::wait() {
  if (!status_) {
    int raw = 0;
    rusage usage{};
    while (wait4(pid_, &raw, 0, &usage) < 0 && errno == EINTR) {}
    ended(raw, usage);
  }
  return *status_;
}

void ChildProcess::ended(int raw, const ::rusage& usage) {
  status_ = exit_status(raw);
  if (WIFSIGNALED(raw)) killed_by_ = WTERMSIG(raw);
  max_rss_kib_ = usage.ru_maxrss;
}

void ChildProcess::signal(int signo) {
  if (running()) kill(pid_, signo);
}

std::filesystem::path sibling_program(const std::string& name) {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path() / name;
}

int run_program(const std::vector<std::string>& argv, dds::ShutdownSignals* forward) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  check_posix(posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ), fmt::format("start {}", argv[0]));
  if (forward != nullptr) forward->attach(&pid, [pid] { ::kill(pid, SIGINT); });
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {}
  if (forward != nullptr) forward->detach(&pid);
  return exit_status(raw);
}

bool wait_for_children(std::vector<ChildProcess*>& children, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    bool any = false;
    for (ChildProcess* c : children) any = !c->poll_exit().has_value() || any;
    if (!any) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void stop_children(std::vector<ChildProcess*>& children, double grace) {
  for (ChildProcess* c : children) c->signal(SIGTERM);
  if (wait_for_children(children, grace)) return;
  for (ChildProcess* c : children) {
    if (c->running()) {
      c->signal(SIGKILL);
      c->wait();
    }
  }
}

}  // namespace barsim::cli
