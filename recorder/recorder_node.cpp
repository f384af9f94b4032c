#include "recorder/recorder_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "runtime/run_close.hpp"
#include "runtime/vehicle_description.hpp"

namespace barsim::recorder {
namespace {

constexpr double kBatchPeriod = 0.02;  // [s] wall clock between batches of rows

}  // namespace

RecorderNode::RecorderNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, std::filesystem::path out)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      last_step_(scenario_.simulation.steps()),
      out_(std::move(out)),
      node_(options, signals, dds::Role::kRecorder, 0, "recorder"),
      recorded_(node_.participant(), dds::kRecordedTopic) {
  // The recorder is not on the critical path: it handles its topics in
  // batches (every kBatchPeriod) instead of waking for every sample.
  using Wake = dds::Node::Wake;
  trajectory_ = &node_.subscribe(dds::kTrajectoryTopic, [this](const auto& m, const auto&) { on_states(m); },
                                 {.wake = Wake::kBatch});
  node_.subscribe(
      dds::kIncidentTopic,
      [this](const dds::Incident& m, const auto&) {
        incidents_.push_back(RunIncident{m.step, m.t, dds::incident_name(m.kind), m.vehicle_id, m.latency, m.message});
        if (m.kind == dds::IncidentKind::kRowsLost) lost_states_.push_back({m.step, m.last_step});
      },
      {.wake = Wake::kBatch});
  node_.subscribe(dds::kReportTopic, [this](const auto& m, const auto&) { on_report(m); }, {.wake = Wake::kBatch});
  node_.subscribe(dds::kVehicleTopic,
                  [this](const dds::VehicleDescription& m, const auto&) {
                    if (m.vehicle_id < 1 || m.vehicle_id > kVehicles) return;
                    const auto index = static_cast<size_t>(m.vehicle_id - 1);
                    laws_[index] = dds::law_of(m, scenario_.control.vehicles[index]);
                  },
                  {.wake = Wake::kBatch});
}

void RecorderNode::on_states(const dds::StateBatch& batch) {
  if (!first_state_at_) first_state_at_ = std::chrono::steady_clock::now();
  for (const dds::PlantSample& state : batch.states) {
    if ((state.flags & dds::kStateEpilogue) != 0) {
      epilogue_ = state;
    } else if (state.step >= next_ && !pending_states_.contains(state.step)) {
      pending_states_.emplace(state.step, state);  // the plant sends kept states again after a gap
    }
  }
}

void RecorderNode::on_report(const dds::EventReport& m) {
  const std::string by = dds::role_name(m.role, m.id);
  if (m.applied) {
    applied_.push_back(AppliedEvent{dds::report_name(m.kind), m.sequence_number, m.step, by, m.origin});
  } else {
    rejected_.push_back(RejectedSample{dds::report_name(m.kind), m.sequence_number, m.step, by, m.origin, m.reason});
  }
}

std::optional<std::string> RecorderNode::why_the_run_ended() const {
  // Only the plant's end counts: it reacts to every other process's failure,
  // and it says why it ended only once the recorder has every state it sent.
  if (const auto gone = node_.peers().lost({dds::Role::kPlant})) return "failed: " + *gone;
  const dds::PeerStatus* plant = node_.peers().find(dds::Role::kPlant, 0);
  if (plant == nullptr) return std::nullopt;
  switch (plant->phase) {
    case dds::Phase::kStopped:
      return "stopped: " + plant->message;
    case dds::Phase::kInterrupted:
      return std::string("interrupted");
    case dds::Phase::kFailed:
      return "failed: " + plant->message;
    default:
      return std::nullopt;
  }
}

void RecorderNode::on_start() {
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for the supervisor's run info");
  node_.wait_until(
      [&] { return node_.run_info().has_value(); }, options_.startup_timeout,
      [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*node_.run_info(), scenario_, options_.clock, "recorder");
  recorder_.emplace(scenario_, out_);
  node_.wait_for_match(*trajectory_, 1, "the plant's trajectory writer", options_.startup_timeout);
  node_.publish_status(dds::Phase::kReady, 0, "recording to " + out_.string());
  fmt::print(stderr, "recorder: recording to {} (run {}, {})\n", out_.string(), node_.run_id(),
             dds::middleware_name(dds::chosen_middleware(options_)));
  started_ = std::chrono::steady_clock::now();
}

bool RecorderNode::state_lost(std::int64_t step) const {
  // The plant reports the states it dropped before this recorder confirmed
  // them; some of those may have arrived all the same. One that is still
  // missing when a later state has arrived never will: the plant's stream
  // is in order, and it sends again only the states it kept.
  const bool reported = std::any_of(lost_states_.begin(), lost_states_.end(),
                                    [&](const dds::StepRange& r) { return step >= r.first && step <= r.last; });
  return reported && !pending_states_.contains(step) && pending_states_.upper_bound(step) != pending_states_.end();
}

std::int64_t RecorderNode::missing_rows() const {
  std::int64_t n = 0;
  for (const dds::StepRange& r : missing_) n += r.last - r.first + 1;
  return n;
}

void RecorderNode::note_missing(std::int64_t row) {
  if (!missing_.empty() && missing_.back().last + 1 == row) {
    missing_.back().last = row;
  } else {
    missing_.push_back({row, row});
  }
}

void RecorderNode::emit_ready_rows() {
  while (next_ <= last_step_) {
    const auto state = pending_states_.find(next_);
    // A row whose state, or the state after it, the plant reported lost is
    // missing for good: note it and go on.
    if (state_lost(next_) || state_lost(next_ + 1)) {
      note_missing(next_);
      if (state != pending_states_.end()) pending_states_.erase(state);
      ++next_;
      continue;
    }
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

void RecorderNode::confirm_rows() {
  if (next_ == confirmed_) return;
  confirmed_ = next_;
  recorded_.write(dds::Recorded{node_.incarnation(), next_});
}

void RecorderNode::emit_rows_after_gaps() {
  // The run ended with states missing: write the rows that can be made from
  // what arrived after the gap, and note the ones between as missing.
  for (auto it = pending_states_.begin(); it != pending_states_.end(); ++it) {
    const std::int64_t k = it->first;
    const auto after = std::next(it);
    const dds::PlantSample* next = after != pending_states_.end() && after->first == k + 1 ? &after->second
                                   : epilogue_ && epilogue_->step == k                     ? &*epilogue_
                                                                                           : nullptr;
    if (next == nullptr || k > last_step_) continue;
    for (; next_ < k; ++next_) note_missing(next_);
    recorder_->add(dds::step_record(it->second, *next));
    statistics_.add(k, *next);
    rejected_commands_ = next->rejected_commands;
    next_ = k + 1;
  }
}

void RecorderNode::finish(const std::string& status) {
  if (!recorder_ || written_) return;
  written_ = true;
  node_.pump(0.0);  // what is still in the readers
  emit_ready_rows();
  if (status != "completed") emit_rows_after_gaps();
  for (const RunIncident& i : incidents_) recorder_->add_incident(i);
  for (const AppliedEvent& e : applied_) recorder_->add_applied(e);
  for (const RejectedSample& r : rejected_) recorder_->add_rejected(r);
  for (size_t j = 0; j < kVehicles; ++j) recorder_->set_law(j, laws_[j]);
  nlohmann::json missing_rows = nlohmann::json::array();
  for (const dds::StepRange& m : missing_) missing_rows.push_back({m.first, m.last});
  // From the first state to the last row: the run's own pace, not its
  // start-up or how it ended.
  const auto now = std::chrono::steady_clock::now();
  const double wall =
      std::chrono::duration<double>(last_row_at_.value_or(now) - first_state_at_.value_or(started_)).count();
  const double steps = static_cast<double>(std::max<std::int64_t>(0, next_ - 1));
  recorder_->finish(
      status, {{"mode", "run"},
               {"run_id", node_.run_id()},
               {"clock", dds::clock_name(options_.clock)},
               {"wall_time_s", wall},
               {"steps_per_second", wall > 0.0 ? steps / wall : 0.0},
               {"real_time_factor", wall > 0.0 ? steps * scenario_.simulation.control_period / wall : 0.0},
               {"control_period_s", scenario_.simulation.control_period},
               {"rejected_commands", rejected_commands_},
               {"missing_rows", missing_rows},
               {"commands", statistics_.to_json()},
               {"step_lateness",
                options_.clock == dds::ClockMode::kRealtime ? statistics_.lateness_json() : nlohmann::json(nullptr)}});
}

void RecorderNode::on_follow() {
  struct Turn {
    RecorderNode& r;
    std::int64_t flushed;
    // The plant's DONE ends the recording: it comes once this recorder
    // confirmed every row, and after every incident and report of the run.
    bool done() const { return r.node_.peers().in_phase(dds::Role::kPlant, 0, {dds::Phase::kDone}); }
    void before_pump() {
      const auto ended = r.why_the_run_ended();
      if (!ended) return;
      r.finish(*ended);
      if (*ended == "interrupted") {
        throw dds::Interrupted("recorder: stopping because the plant was interrupted: " +
                               r.node_.peers().find(dds::Role::kPlant, 0)->message);
      }
      throw std::runtime_error("recorder: the run ended early: " + *ended);
    }
    std::int64_t progress() const { return r.next_; }
    bool held() const { return r.node_.peers().plant_paused(); }
    std::string stall(double bound) const {
      return fmt::format("no new step for {} s (have {} of {})", bound, r.next_, r.last_step_ + 1);
    }
    void after_pump() {
      r.emit_ready_rows();
      if (r.finished() && !r.last_row_at_) r.last_row_at_ = std::chrono::steady_clock::now();
      // Rows reach the file once per batch period: a live run can be followed
      // in trajectory.csv, and a killed recorder loses at most one period's rows.
      if (r.next_ != flushed) r.recorder_->flush();
      flushed = r.next_;
      r.confirm_rows();
    }
  } turn{*this, next_};
  const double bound = options_.startup_timeout + 3.0 * options_.step_timeout;
  dds::follow(node_, {bound, bound, kBatchPeriod}, turn);
}

std::string RecorderNode::on_done() {
  node_.pump(0.0);  // what is still in the readers
  emit_ready_rows();
  if (!finished()) {
    const std::string status =
        fmt::format("failed: the plant reported the run done, but this recorder holds the rows up to {} of {}",
                    next_ - 1, last_step_);
    finish(status);
    throw std::runtime_error("recorder: " + status.substr(8));
  }
  if (!missing_.empty()) {  // the plant dropped states this recorder had not confirmed: never a success
    const std::string status = fmt::format(
        "failed: the recording misses the rows of steps {} to {} ({} rows): the plant dropped states before this "
        "recorder confirmed them",
        missing_.front().first, missing_.back().last, missing_rows());
    finish(status);
    throw std::runtime_error("recorder: " + status.substr(8));
  }
  finish("completed");
  fmt::print(stderr, "recorder: wrote {} rows to {}\n", recorder_->rows(), out_.string());
  return fmt::format("wrote {} rows", recorder_->rows());
}

void RecorderNode::on_end(dds::Phase phase, const std::exception& why) {
  if (phase == dds::Phase::kInterrupted) return finish("interrupted");
  finish(dynamic_cast<const dds::WatchdogExpired*>(&why) != nullptr ? "stalled"
                                                                    : fmt::format("failed: {}", why.what()));
}

void RecorderNode::run() {
  dds::drive(node_, *this, {dds::Departure::kAfterTheSupervisor, dds::Departure::kAfterTheSupervisor},
             options_.startup_timeout);
}

}  // namespace barsim::recorder
