// A child program started by `barsim run`: its own process group (so a
// terminal's Ctrl-C reaches only the launcher, which forwards one SIGTERM),
// its stdout and stderr captured through a pipe, prefixed and logged, and
// stopped by PID.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "runtime/process/signals.hpp"

namespace barsim::cli {

class ChildProcess {
 public:
  /// Starts argv[0] with argv; output goes to log and, line by line, to the sink.
  ChildProcess(std::string name, const std::vector<std::string>& argv, const std::filesystem::path& log);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  int output_fd() const { return fd_; }

  /// Reads what is available; calls sink(name, line) for each complete line.
  void drain(const std::function<void(const std::string&, const std::string&)>& sink);
  /// The exit status once the child ended (128 + signal when killed by one).
  std::optional<int> poll_exit();
  /// The signal that ended the child, if one did (it did not exit by itself).
  std::optional<int> killed_by() const { return killed_by_; }
  bool running() const { return !status_.has_value(); }
  std::optional<int> status() const { return status_; }
  /// Its peak resident memory [KiB], once it ended.
  long max_rss_kib() const { return max_rss_kib_; }
  /// The last lines it printed (for error reports).
  const std::deque<std::string>& last_lines() const { return tail_; }

  void signal(int signo);
  /// Blocks until the child ends and records its status.
  int wait();

 private:
  /// Records how it ended, from wait4's status and usage.
  void ended(int raw, const ::rusage& usage);

  std::string name_;
  pid_t pid_ = -1;
  int fd_ = -1;
  std::ofstream log_;
  std::string partial_;
  std::deque<std::string> tail_;
  std::optional<int> status_;
  std::optional<int> killed_by_;
  long max_rss_kib_ = 0;
};

/// The barsim program `name` installed next to the running executable.
std::filesystem::path sibling_program(const std::string& name);

/// Runs a program with this process's stdout and stderr and returns its
/// exit status (128 + signal when killed by one). With `forward`, the first
/// signal it receives is sent on to the program as SIGINT.
int run_program(const std::vector<std::string>& argv, dds::ShutdownSignals* forward = nullptr);

/// Sends SIGTERM to every running child, waits up to grace seconds, then
/// SIGKILLs what is left and reaps everything.
void stop_children(std::vector<ChildProcess*>& children, double grace);

/// Waits up to seconds for every child to end by itself; true if they all did.
bool wait_for_children(std::vector<ChildProcess*>& children, double seconds);

}  // namespace barsim::cli
