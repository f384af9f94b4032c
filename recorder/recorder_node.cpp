#include "recorder/recorder_node.hpp"

#include <fmt/format.h>

#include "runtime/process/run_close.hpp"

namespace barsim::recorder {
namespace {

constexpr double kBatchPeriod = 0.02;  // [s] wall clock between batches of rows

}  // namespace

RecorderNode::RecorderNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, std::filesystem::path out)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      out_(std::move(out)),
      node_(options, signals, dds::Role::kRecorder, 0, "recorder"),
      recorded_(node_.participant(), dds::kRecordedTopic),
      logic_(scenario_, RunFacts{node_.run_id(), options.clock, options.domain, node_.incarnation()}, *this) {
  // The recorder is not on the critical path: it handles its topics in
  // batches (every kBatchPeriod) instead of waking for every sample.
  using Wake = dds::Node::Wake;
  trajectory_ = &node_.subscribe(dds::kTrajectoryTopic, [this](const auto& m, const auto&) { logic_.on_states(m); },
                                 {.wake = Wake::kBatch});
  node_.subscribe(dds::kIncidentTopic, [this](const auto& m, const auto&) { logic_.on_incident(m); },
                  {.wake = Wake::kBatch});
  node_.subscribe(dds::kReportTopic, [this](const auto& m, const auto&) { logic_.on_report(m); },
                  {.wake = Wake::kBatch});
  node_.subscribe(dds::kProgressTopic, [this](const auto& m, const auto&) { logic_.on_progress(m); },
                  {.wake = Wake::kBatch});
  node_.subscribe(dds::kVehicleTopic, [this](const auto& m, const auto&) { logic_.on_vehicle(m); },
                  {.wake = Wake::kBatch});
}

void RecorderNode::on_start() {
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for the supervisor's run info");
  node_.wait_until(
      [&] { return node_.run_info().has_value(); }, options_.startup_timeout,
      [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*node_.run_info(), scenario_, options_.clock, "recorder");
  logic_.start(out_);
  node_.wait_for_match(*trajectory_, 1, "the plant's trajectory writer", options_.startup_timeout);
  node_.publish_status(dds::Phase::kReady, 0, "recording to " + out_.string());
  fmt::print(stderr, "recorder: recording to {} (run {}, {})\n", out_.string(), node_.run_id(),
             dds::middleware_name(node_.config().middleware));
}

void RecorderNode::on_follow() {
  struct Turn {
    RecorderNode& r;
    bool done() const { return r.logic_.plant_done(); }
    void before_pump() {
      r.logic_.check_the_place();
      const std::optional<RunOutcome> ended = r.logic_.ended_early();
      if (!ended) return;
      r.logic_.finish(*ended);
      if (ended->status == RunStatus::kInterrupted) {
        throw dds::Interrupted("recorder: stopping because the plant was interrupted: " + r.plant()->message);
      }
      throw std::runtime_error("recorder: the run ended early: " + status_text(*ended));
    }
    std::int64_t progress() const { return r.logic_.progress(); }
    bool held() const { return r.logic_.plant_held(); }
    std::string stall(double bound) const { return r.logic_.stall(bound); }
    void after_pump() { r.logic_.advance(); }
  } turn{*this};
  const double bound = options_.startup_timeout + 3.0 * options_.step_timeout;
  dds::follow(node_, {bound, bound, kBatchPeriod}, turn);
}

std::string RecorderNode::on_done() {
  logic_.check_the_place();
  const RunOutcome outcome = logic_.complete();
  if (outcome.status != RunStatus::kCompleted) throw std::runtime_error("recorder: " + outcome.reason);
  fmt::print(stderr, "recorder: wrote {} rows to {}\n", logic_.rows(), out_.string());
  return fmt::format("wrote {} rows", logic_.rows());
}

void RecorderNode::on_end(dds::Phase phase, const std::exception& why) { logic_.end(phase, why); }

void RecorderNode::run() {
  dds::drive(node_, *this, {dds::Departure::kAfterTheSupervisor, dds::Departure::kAfterTheSupervisor},
             options_.startup_timeout);
}

}  // namespace barsim::recorder
