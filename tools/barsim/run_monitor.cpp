#include "tools/barsim/run_monitor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/run_identity.hpp"

namespace barsim::cli {

RunMonitor::RunMonitor(const dds::NodeConfig& node)
    : participant_(dds::open_participant({node.options.domain,
                                          dds::read_middleware_config(node.middleware_config_file, node.middleware),
                                          0.0, node.middleware, dds::node_security(node, dds::Role::kLauncher, 0)})),
      runs_(participant_->create_reader(
          dds::kRunTopic, {.wake = dds::Wake::kBatch, .state_changes = true},
          [this](const dds::RunAnnouncement& m, const dds::SampleInfo& info) { lobby_.update(m, info); })),
      statuses_(joined(*participant_, node.run_id)
                    .create_reader(dds::kStatusTopic, {.wake = dds::Wake::kBatch, .state_changes = true},
                                   [this](const dds::StatusMessage& m, const dds::SampleInfo& info) {
                                     peers_.update(m, info);
                                     if (info.alive) heard_.insert(m.incarnation);
                                     if (!info.alive) heard_.erase(m.incarnation);
                                     if (m.role == dds::Role::kSupervisor && m.message.starts_with("phase: ")) {
                                       phase_ = m.message.substr(7);
                                     }
                                   })),
      progress_(
          participant_->create_reader(dds::kProgressTopic, {.wake = dds::Wake::kBatch},
                                      [this](const dds::Progress& m, const dds::SampleInfo&) { step_ = m.step; })) {}

void RunMonitor::poll() {
  runs_->take();
  statuses_->take();
  progress_->take();
}

void RunMonitor::refuse_a_run_id_in_use(const dds::NodeConfig& node, const dds::ShutdownSignals& signals) {
  dds::DiscoveryWait discovery;
  const dds::Watchdog bound(node.options.startup_timeout);
  for (;;) {
    poll();
    const std::int32_t heard = static_cast<std::int32_t>(lobby_.announcements() + heard_.size());
    if (discovery.settled(runs_->matched() + statuses_->matched(), heard)) break;
    if (bound.expired() || signals.received() != 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto taken = [&](const std::string& why) {
    return dds::PlaceTaken(
        fmt::format("barsim run: run {} on domain {} is taken: {}; give another --run-id, or none "
                    "for a new run",
                    node.run_id, node.options.domain, why));
  };
  if (const auto holder = lobby_.holder(node.run_id)) {
    throw taken(fmt::format("its supervisor is {} (scenario \"{}\")", holder->supervisor, holder->scenario));
  }
  if (peers_.anyone_present()) throw taken("its processes are on the domain, without a supervisor");
}

bool RunMonitor::plant_running() const {
  return peers_.in_phase(dds::Role::kPlant, 0, {dds::Phase::kRunning, dds::Phase::kDone});
}

dds::Participant& RunMonitor::joined(dds::Participant& participant, const std::string& run_id) {
  participant.join_run(dds::run_partition(run_id));
  return participant;
}

std::string progress_text(const RunOptions& o, const Scenario& s, const RunMonitor& monitor, double wall_running) {
  const double h = s.simulation.control_period;
  const std::int64_t step = std::max<std::int64_t>(0, monitor.plant_step());
  const double t = static_cast<double>(step) * h;
  const std::string rtf = wall_running > 0.2 ? fmt::format("{:.1f}x real time", t / wall_running) : "";
  return fmt::format("[{}] t = {:.2f} / {:.2f} s  (step {} / {})  {}  phase: {}", dds::clock_name(o.node.clock), t,
                     static_cast<double>(s.simulation.steps()) * h, step, s.simulation.steps(), rtf,
                     monitor.plant_running() ? monitor.phase() : "starting");
}

}  // namespace barsim::cli
