#include "supervisor/supervisor_node.hpp"

#include <fmt/format.h>

#include "runtime/process/run_close.hpp"

namespace barsim::supervisor {
namespace {

constexpr double kFollowPoll = 0.25;  // [s]

}  // namespace

SupervisorNode::SupervisorNode(const dds::NodeOptions& options, const SupervisorOptions& supervisor,
                               dds::ShutdownSignals& signals)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      node_(options, signals, dds::Role::kSupervisor, 0, "supervisor"),
      runs_(node_.participant(), dds::kRunTopic, options.liveliness_lease),
      setpoints_(node_.participant(), dds::kSetpointTopic),
      disturbances_(node_.participant(), dds::kDisturbanceTopic),
      grants_(node_.participant(), dds::kGrantTopic),
      logic_(scenario_, supervisor,
             {node_.run_id(), options.domain, node_.incarnation(), node_.origin(), options.clock}, *this) {
  node_.subscribe(dds::kProgressTopic, [this](const auto& m, const auto&) { logic_.on_progress(m.step); });
}

void SupervisorNode::note(const std::string& line) { fmt::print(stderr, "{}: {}\n", node_.name(), line); }

void SupervisorNode::wait_for_participants() {
  logic_.announce(dds::wall_clock_ns());
  node_.wait_until(
      [&] {
        logic_.check_the_peers();
        logic_.check_the_place();
        return logic_.missing().empty();
      },
      // The plant itself waits up to the startup timeout for the agents.
      2.0 * options_.startup_timeout,
      [&] {
        return fmt::format("still waiting for {} after {} s", fmt::join(logic_.missing(), ", "),
                           2.0 * options_.startup_timeout);
      });
}

void SupervisorNode::on_start() {
  wait_for_participants();
  logic_.start();
}

void SupervisorNode::on_follow() {
  struct Turn {
    SupervisorLogic& logic;
    bool done() const { return logic.finished(); }
    void before_pump() {
      logic.check_the_peers();
      logic.advance();
    }
    std::int64_t progress() const { return logic.plant_step(); }
    bool held() const { return logic.held(); }
    std::string stall(double bound) const { return logic.stall_reason(bound); }
    void after_pump() {}
  } turn{logic_};
  // Pumps at least every kFollowPoll: a loss stands a while after it is
  // noticed (peers.hpp), and nothing wakes the waitset when it does.
  const double bound = 3.0 * options_.step_timeout + options_.startup_timeout;
  dds::follow(node_, {bound, bound, kFollowPoll}, turn);
}

std::string SupervisorNode::on_done() {
  node_.wait_until([&] { return logic_.recorder_done(); }, options_.startup_timeout,
                   [&] { return fmt::format("the recorder did not finish within {} s", options_.startup_timeout); });
  return logic_.finish();
}

void SupervisorNode::run() {
  // The first to leave a run, once the recorder has written it; when the run
  // failed, after the recorder's final status.
  dds::drive(node_, *this, {dds::Departure::kAtOnce, dds::Departure::kAfterTheRecorder}, options_.startup_timeout);
}

}  // namespace barsim::supervisor
