#include "recorder/recorder_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <numeric>

#include "runtime/run_close.hpp"

namespace barsim::recorder {
namespace {

constexpr double kBatchPeriod = 0.02;  // [s] wall clock between batches of rows

}  // namespace

void CommandStatistics::add(std::int64_t k, const dds::PlantSample& next) {
  for (size_t j = 0; j < 2; ++j) {
    ages_[j].push_back(next.held[j].age);
    if (next.held[j].step < k) ++misses_[j];
  }
}

nlohmann::json CommandStatistics::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (int j = 0; j < 2; ++j) {
    std::vector<double> a = ages_[j];
    nlohmann::json v{{"deadline_misses", misses_[j]}, {"steps", a.size()}};
    if (!a.empty()) {
      std::sort(a.begin(), a.end());
      v["age_mean_ms"] = 1e3 * std::accumulate(a.begin(), a.end(), 0.0) / static_cast<double>(a.size());
      v["age_p50_ms"] = 1e3 * a[a.size() / 2];
      v["age_p99_ms"] = 1e3 * a[std::min(a.size() - 1, a.size() * 99 / 100)];
      v["age_max_ms"] = 1e3 * a.back();
    }
    out[std::to_string(j + 1)] = v;
  }
  return out;
}

RecorderNode::RecorderNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, std::filesystem::path out)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      last_step_(scenario_.simulation.steps()),
      out_(std::move(out)),
      node_(options, signals, barsim_msg_ROLE_RECORDER, 0, "recorder") {
  // The recorder is not on the critical path: it handles the stream topics in
  // batches (every kBatchPeriod) instead of waking for every sample.
  trajectory_ = &node_.subscribe(dds::kTrajectoryTopic, [this](const barsim_msg_StateBatch& m, const auto&) {
    for (std::uint32_t k = 0; k < m.states._length; ++k) {
      const barsim_msg_SystemState& state = m.states._buffer[k];
      if ((state.flags & barsim_msg_STATE_EPILOGUE) != 0) {
        epilogue_ = dds::from_msg(state);
      } else {
        pending_states_.emplace(state.step, dds::from_msg(state));
      }
    }
  }, {.wake = dds::Node::Wake::kBatch});
  node_.subscribe(dds::kIncidentTopic, [this](const barsim_msg_Incident& m, const auto&) {
    static const char* kinds[] = {"", "fault", "lost", "rejoined", "refused"};
    incidents_.push_back(RunIncident{m.step, m.t, m.kind >= 1 && m.kind <= 4 ? kinds[m.kind] : "incident",
                                     m.vehicle_id, m.latency, m.message});
  }, {.wake = dds::Node::Wake::kBatch});
  node_.subscribe(dds::kStatusTopic, [this](const auto& m, const auto& info) { peers_.update(m, info); },
                  {.state_changes = true});
  node_.subscribe(dds::kRunTopic, [this](const auto& m, const auto&) { run_ = dds::from_msg(m); });
}

std::optional<std::string> RecorderNode::why_the_run_ended() const {
  // Only the plant's end counts: it reacts to every other process's failure,
  // and it says why it ended only once the recorder has every state it sent.
  if (const auto gone = peers_.lost({barsim_msg_ROLE_PLANT})) return "failed: " + *gone;
  const dds::PeerStatus* plant = peers_.find(barsim_msg_ROLE_PLANT, 0);
  if (plant == nullptr) return std::nullopt;
  switch (plant->phase) {
    case barsim_msg_PHASE_STOPPED: return "stopped: " + plant->message;
    case barsim_msg_PHASE_INTERRUPTED: return std::string("interrupted");
    case barsim_msg_PHASE_FAILED: return "failed: " + plant->message;
    default: return std::nullopt;
  }
}

void RecorderNode::start() {
  node_.publish_status(barsim_msg_PHASE_STARTING, 0, "waiting for the supervisor's run info");
  node_.wait_until([&] { return run_.has_value(); }, options_.startup_timeout,
                   [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*run_, scenario_, options_.clock, "recorder");
  recorder_.emplace(scenario_, out_);
  node_.wait_for_match(trajectory_->reader(), 1, "the plant's trajectory writer", options_.startup_timeout);
  node_.publish_status(barsim_msg_PHASE_READY, 0, "recording to " + out_.string());
  fmt::print(stderr, "recorder: recording to {}\n", out_.string());
}

void RecorderNode::emit_ready_rows() {
  while (next_ <= last_step_) {
    const auto state = pending_states_.find(next_);
    if (state == pending_states_.end()) return;
    // The next state closes a row; after the last one the plant sends the
    // epilogue (at the end of the run, or where it stopped it early).
    const dds::PlantSample* next = nullptr;
    if (const auto after = pending_states_.find(next_ + 1); after != pending_states_.end()) {
      next = &after->second;
    } else if (epilogue_ && epilogue_->step == next_) {
      next = &*epilogue_;
    } else {
      return;
    }
    recorder_->add(dds::step_record(state->second, *next));
    statistics_.add(state->second.step, *next);
    rejected_commands_ = next->rejected_commands;
    pending_states_.erase(state);
    ++next_;
  }
}

void RecorderNode::finish(const std::string& status) {
  if (!recorder_) return;
  node_.pump(0.0);  // what is still in the readers
  emit_ready_rows();
  // The scenario's timeline, as the supervisor issued it (the run info check
  // makes sure it is the same one); the wire may carry strays the nodes refused.
  for (const SetpointEvent& e : scenario_.setpoints) recorder_->add_event(e);
  for (const DisturbanceEvent& e : scenario_.disturbances) recorder_->add_event(e);
  for (const RunIncident& i : incidents_) recorder_->add_incident(i);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const double steps = static_cast<double>(std::max<std::int64_t>(0, next_ - 1));
  recorder_->finish(status, {{"mode", "run"},
                             {"clock", dds::clock_name(options_.clock)},
                             {"wall_time_s", wall},
                             {"steps_per_second", wall > 0.0 ? steps / wall : 0.0},
                             {"real_time_factor", wall > 0.0 ? steps * scenario_.simulation.control_period / wall : 0.0},
                             {"control_period_s", scenario_.simulation.control_period},
                             {"rejected_commands", rejected_commands_},
                             {"commands", statistics_.to_json()}});
}

void RecorderNode::run() {
  try {
    start();
    started_ = std::chrono::steady_clock::now();
    dds::Watchdog idle(options_.startup_timeout + 3.0 * options_.step_timeout);
    std::int64_t seen = next_;
    while (!finished()) {
      if (const auto ended = why_the_run_ended()) {
        finish(*ended);
        if (*ended == "interrupted") {
          throw dds::Interrupted("recorder: stopping because the plant was interrupted: " +
                                 peers_.find(barsim_msg_ROLE_PLANT, 0)->message);
        }
        throw std::runtime_error("recorder: the run ended early: " + *ended);
      }
      if (node_.shutdown_requested()) {
        finish("interrupted");
        throw dds::Interrupted(fmt::format("recorder: interrupted after {} steps", next_));
      }
      if (idle.expired()) {
        finish("stalled");
        throw dds::WatchdogExpired(fmt::format("recorder: no new step for {} s (have {} of {})", idle.bound(), next_,
                                               last_step_ + 1));
      }
      node_.pump(std::min(kBatchPeriod, idle.remaining()));
      emit_ready_rows();
      // Rows reach the file once per batch period: a live run can be followed
      // in trajectory.csv, and a killed recorder loses at most one period's rows.
      if (next_ != seen) recorder_->flush();
      if (next_ != seen || peers_.plant_paused()) {
        seen = next_;
        idle.restart();
      }
    }
    finish("completed");
    node_.publish_status(barsim_msg_PHASE_DONE, last_step_, fmt::format("wrote {} rows", recorder_->rows()));
    fmt::print(stderr, "recorder: wrote {} rows to {}\n", recorder_->rows(), out_.string());
    dds::leave_after_the_supervisor(node_, peers_, options_.startup_timeout);
  } catch (const dds::Interrupted& e) {
    node_.publish_status(barsim_msg_PHASE_INTERRUPTED, next_, e.what());
    throw;
  } catch (const std::exception& e) {
    node_.publish_status(barsim_msg_PHASE_FAILED, next_, e.what());
    dds::leave_after_the_supervisor(node_, peers_, options_.startup_timeout);
    throw;
  }
}

}  // namespace barsim::recorder
