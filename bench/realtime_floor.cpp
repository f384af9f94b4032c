// The machine's floor for a realtime run (docs/performance.md, "Hard real
// time"): the exchange of a 1 kHz barsim step without DDS and without the
// model. A "plant" process sends a state-sized datagram to two "agent"
// processes at every deadline over loopback UDP; each agent answers at once
// with a command-sized one. At deadline k the plant counts, per agent, a miss
// if the answer to step k has not arrived, as the plant node does; it paces
// with barsim's Pacer, waits for answers until 0.5 ms before the deadline and
// takes what came during the pacer's sleep and spin at it, and --rt-priority and --poll-idle are barsim's own
// StepScheduling and IdlePoller. What misses here, no middleware can deliver on this machine.
//
// Usage: bench_realtime_floor [--seconds 20] [--period 0.001] [--rt-priority N] [--poll-idle]
// Prints one JSON object: steps, misses [%], the answers' round trip p99 and
// max [ms], the plant's lateness p99 and max [ms], and the share of the
// misses [%] whose deadline falls in the busiest 5 ms of CLOCK_MONOTONIC's
// 100 ms cycle (about 5 % if they come at random; this VM's host stops a busy
// virtual CPU for about 1 ms at 10 Hz, docs/performance.md).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <system_error>

#include "runtime/process/realtime.hpp"
#include "runtime/protocol/latency_histogram.hpp"

namespace {

using barsim::dds::Pacer;

constexpr std::size_t kStateBytes = 520;   // a SystemState sample's size on the wire
constexpr std::size_t kCommandBytes = 64;  // about a VehicleCommand's
constexpr int kAgents = 2;
constexpr std::int64_t kStop = -1;  // the step number that ends an agent

struct Options {
  double seconds = 20.0;
  double period = 0.001;
  int rt_priority = 0;
  bool poll_idle = false;
};

[[noreturn]] void fail(const std::string& what) { throw std::system_error(errno, std::generic_category(), what); }

/// A UDP socket bound to 127.0.0.1 on a port the kernel picks.
class LoopbackSocket {
 public:
  LoopbackSocket() : fd_(socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    if (fd_ < 0) fail("socket");
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) fail("bind 127.0.0.1");
    socklen_t length = sizeof address_;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&address_), &length) != 0) fail("getsockname");
  }
  ~LoopbackSocket() { close(fd_); }
  LoopbackSocket(const LoopbackSocket&) = delete;
  LoopbackSocket& operator=(const LoopbackSocket&) = delete;

  const sockaddr_in& address() const { return address_; }
  void send(const sockaddr_in& to, std::int64_t step, std::size_t bytes) const {
    std::array<unsigned char, kStateBytes> buffer{};
    std::memcpy(buffer.data(), &step, sizeof step);
    if (sendto(fd_, buffer.data(), bytes, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0) fail("sendto");
  }
  /// The step of a datagram waiting within timeout_ns (negative: forever), or nothing.
  bool receive(std::int64_t timeout_ns, std::int64_t& step, sockaddr_in* from = nullptr) const {
    pollfd p{fd_, POLLIN, 0};
    const timespec timeout{static_cast<time_t>(timeout_ns / 1'000'000'000),
                           static_cast<long>(timeout_ns % 1'000'000'000)};
    if (ppoll(&p, 1, timeout_ns < 0 ? nullptr : &timeout, nullptr) <= 0) return false;
    std::array<unsigned char, kStateBytes> buffer{};
    socklen_t length = sizeof(sockaddr_in);
    if (recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(from), from ? &length : nullptr) <
        static_cast<ssize_t>(sizeof step)) {
      fail("recvfrom");
    }
    std::memcpy(&step, buffer.data(), sizeof step);
    return true;
  }

 private:
  int fd_;
  sockaddr_in address_{};
};

/// An agent: answers every state with a command for the same step.
void run_agent(const LoopbackSocket& socket, int rt_priority) {
  barsim::dds::StepScheduling scheduling(rt_priority, false, "agent");
  std::int64_t step = 0;
  sockaddr_in plant{};
  while (socket.receive(5'000'000'000, step, &plant) && step != kStop) socket.send(plant, step, kCommandBytes);
}

constexpr std::int64_t kCycle_ns = 100'000'000;  // the 100 ms cycle of the phase figure
constexpr std::int64_t kPhaseBin_ns = 5'000'000;
constexpr std::size_t kPhaseBins = kCycle_ns / kPhaseBin_ns;

struct Figures {
  std::int64_t steps = 0;
  std::int64_t misses = 0;                          // summed over the agents
  std::array<std::int64_t, kPhaseBins> by_phase{};  // misses by their deadline's phase in the cycle
  barsim::dds::LatencyHistogram round_trip;         // [s], as the plant node's statistics
  barsim::dds::LatencyHistogram lateness;
};

/// Which agent a datagram came from (kAgents: none of them).
std::size_t agent_of(const sockaddr_in& from, const std::array<sockaddr_in, kAgents>& agents) {
  std::size_t i = 0;
  while (i < agents.size() && agents[i].sin_port != from.sin_port) ++i;
  return i;
}

/// The plant: a state to each agent at every deadline, misses counted at the next.
Figures run_plant(const LoopbackSocket& socket, const std::array<sockaddr_in, kAgents>& agents, const Options& o) {
  barsim::dds::StepScheduling scheduling(o.rt_priority, false, "plant");
  const barsim::dds::IdlePoller poller(o.poll_idle);
  const auto h_ns = static_cast<std::int64_t>(o.period * 1e9);
  Figures f;
  f.steps = std::llround(o.seconds / o.period);
  const Pacer pacer;
  const std::int64_t start = Pacer::now_ns() + h_ns;
  for (std::int64_t k = 0; k < f.steps; ++k) {
    const std::int64_t sent = Pacer::now_ns();
    for (const sockaddr_in& agent : agents) socket.send(agent, k, kStateBytes);
    const std::int64_t deadline = start + (k + 1) * h_ns;
    std::array<bool, kAgents + 1> answered{};  // the last one: a datagram from elsewhere
    std::int64_t step = 0;
    sockaddr_in from{};
    auto take = [&](std::int64_t timeout_ns) {
      if (!socket.receive(timeout_ns, step, &from)) return false;
      const std::size_t i = agent_of(from, agents);
      if (step == k && !answered[i]) {
        answered[i] = true;
        f.round_trip.add(static_cast<double>(Pacer::now_ns() - sent) * 1e-9);
      }
      return true;
    };
    // Until shortly before the deadline, as the plant node's waits; then the pacer.
    const std::int64_t end_of_waits = Pacer::end_of_waits(deadline, h_ns);
    for (std::int64_t left = end_of_waits - Pacer::now_ns(); left > 0 && !(answered[0] && answered[1]);
         left = end_of_waits - Pacer::now_ns()) {
      take(left);
    }
    f.lateness.add(static_cast<double>(pacer.wait_until(deadline)) * 1e-9);
    while (take(0)) {}  // what came during the pacer's sleep and spin
    const auto missed = std::count(answered.begin(), answered.begin() + kAgents, false);
    f.misses += missed;
    f.by_phase[static_cast<std::size_t>(deadline % kCycle_ns / kPhaseBin_ns)] += missed;
  }
  return f;
}

Options parse(int argc, char** argv) {
  Options o;
  CLI::App app{"The machine's floor for a 1 kHz realtime step: the exchange without DDS"};
  app.add_option("--seconds", o.seconds, "run length [s]")->check(CLI::PositiveNumber);
  app.add_option("--period", o.period, "step period [s]")->check(CLI::Range(1e-4, 1.0));
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority of the three processes (0: normal)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--poll-idle", o.poll_idle, "keep every CPU from halting (barsim's IdlePoller)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::exit(app.exit(e));
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    const LoopbackSocket plant;
    std::array<pid_t, kAgents> children{};
    std::array<sockaddr_in, kAgents> agents{};
    for (int i = 0; i < kAgents; ++i) {
      const LoopbackSocket agent;
      agents[static_cast<std::size_t>(i)] = agent.address();
      children[static_cast<std::size_t>(i)] = fork();
      if (children[static_cast<std::size_t>(i)] < 0) fail("fork");
      if (children[static_cast<std::size_t>(i)] == 0) {
        run_agent(agent, o.rt_priority);
        _exit(0);
      }
    }
    const Figures f = run_plant(plant, agents, o);
    for (const sockaddr_in& agent : agents) plant.send(agent, kStop, kCommandBytes);
    for (const pid_t child : children) {
      int status = 0;
      if (waitpid(child, &status, 0) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw std::runtime_error(fmt::format("agent process {} did not end cleanly (status {})", child, status));
      }
    }
    fmt::print(
        "{{\"steps\": {}, \"misses\": {:.4f}, \"round_trip_p99_ms\": {:.4f}, \"round_trip_max_ms\": {:.4f}, "
        "\"lateness_p99_ms\": {:.4f}, \"lateness_max_ms\": {:.4f}, \"misses_at_one_phase\": {:.1f}}}\n",
        f.steps, 100.0 * static_cast<double>(f.misses) / static_cast<double>(f.steps * kAgents),
        1e3 * f.round_trip.quantile(0.99), 1e3 * f.round_trip.max(), 1e3 * f.lateness.quantile(0.99),
        1e3 * f.lateness.max(),
        f.misses == 0 ? 0.0
                      : 100.0 * static_cast<double>(*std::max_element(f.by_phase.begin(), f.by_phase.end())) /
                            static_cast<double>(f.misses));
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_realtime_floor: {}\n", e.what());
    return 1;
  }
}
