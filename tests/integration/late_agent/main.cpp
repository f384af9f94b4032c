// barsim-late-agent SCENARIO --vehicle N --answer-after MS [--die-at-final] [agent options]
//
// A test tool, not part of barsim: barsim's reference agent (its law on the
// bridge kit) that holds each answer until MS milliseconds after its state
// arrived, as a bridge whose autopilot link takes most of a period would.
// tests/integration/test_distributed.py checks that a realtime plant applies
// at a deadline every command that arrived before it, however close. With
// --die-at-final it dies (SIGKILL) on the run's final state instead of
// answering it (tests/integration/test_run_end.py).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "barsim/bridge.hpp"
#include "uav_agent/reference_law.hpp"

namespace {

using Clock = std::chrono::steady_clock;

class LateLaw : public barsim::bridge::Law {
 public:
  LateLaw(const barsim::bridge::Vehicle& vehicle, Clock::duration answer_after, bool die_at_final)
      : law_(vehicle), answer_after_(answer_after), die_at_final_(die_at_final) {}

  barsim::bridge::Command update(const barsim::bridge::State& state, const barsim::bridge::Setpoint& setpoint,
                                 const barsim::bridge::Vehicle& vehicle) override {
    if (state.final && die_at_final_) std::raise(SIGKILL);
    const Clock::time_point answer_at = Clock::now() + answer_after_;
    const barsim::bridge::Command command = law_.update(state, setpoint, vehicle);
    // Sleep to 0.3 ms before, then spin: a sleep alone may wake late by more
    // than the margin the test leaves before the plant's deadline.
    std::this_thread::sleep_until(answer_at - std::chrono::microseconds(300));
    while (Clock::now() < answer_at) {}
    return command;
  }
  std::map<std::string, double> parameters() const override { return law_.parameters(); }

 private:
  barsim::agent::ReferenceLaw law_;
  Clock::duration answer_after_;
  bool die_at_final_;
};

}  // namespace

int main(int argc, char** argv) {
  // --answer-after MS and --die-at-final are this tool's; every other argument is the kit's.
  std::vector<char*> kit_arguments;
  double answer_after_ms = -1.0;
  bool die_at_final = false;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--answer-after" && i + 1 < argc) {
      answer_after_ms = std::stod(argv[++i]);
    } else if (std::string(argv[i]) == "--die-at-final") {
      die_at_final = true;
    } else {
      kit_arguments.push_back(argv[i]);
    }
  }
  if (answer_after_ms < 0.0) {
    std::fprintf(stderr, "barsim-late-agent: --answer-after MS (>= 0) is required\n");
    return 2;
  }
  const auto answer_after =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(answer_after_ms));
  return barsim::bridge::run_agent(static_cast<int>(kit_arguments.size()), kit_arguments.data(), "barsim-late-agent",
                                   [answer_after, die_at_final](const barsim::bridge::Vehicle& vehicle) {
                                     return std::make_unique<LateLaw>(vehicle, answer_after, die_at_final);
                                   });
}
