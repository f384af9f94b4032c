#include "recorder/recorder_logic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "runtime/protocol/cable_check.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/run_lobby.hpp"
#include "runtime/protocol/vehicle_description.hpp"
#include "runtime/protocol/watchdog.hpp"

namespace barsim::recorder {
namespace {

constexpr const char* kRecorder = "recorder";  ///< the failing process, when it is this one

}  // namespace

RecorderLogic::RecorderLogic(const Scenario& scenario, RunFacts facts, RecorderTransport& transport)
    : scenario_(&scenario), facts_(std::move(facts)), transport_(&transport), last_step_(scenario.simulation.steps()) {}

void RecorderLogic::on_states(const dds::StateBatch& batch) {
  if (!first_state_at_) first_state_at_ = std::chrono::steady_clock::now();
  for (const dds::PlantSample& state : batch.states) {
    // Its cables go into the recording as they came: a state whose cable
    // fields no plant could send fails the recording (the wire is not trusted).
    if (const auto problem = dds::cable_problem(state.cables)) {
      throw std::runtime_error(fmt::format("refused the plant's state {}: {}", state.step, *problem));
    }
    if ((state.flags & dds::kStateEpilogue) != 0) {
      epilogue_ = state;
    } else if (state.step >= next_ && !pending_states_.contains(state.step)) {
      pending_states_.emplace(state.step, state);  // the plant sends kept states again after a gap
    }
  }
}

void RecorderLogic::on_incident(const dds::Incident& m) {
  incidents_.push_back(RunIncident{m.step, m.t, dds::incident_name(m.kind), m.vehicle_id, m.latency, m.message});
  if (m.kind == dds::IncidentKind::kRowsLost) lost_states_.push_back({m.step, m.last_step});
}

void RecorderLogic::on_report(const dds::EventReport& m) {
  const std::string by = dds::role_name(m.role, m.id);
  if (m.applied) {
    applied_.push_back(AppliedEvent{dds::report_name(m.kind), m.sequence_number, m.step, by, m.origin});
  } else {
    rejected_.push_back(RejectedSample{dds::report_name(m.kind), m.sequence_number, m.step, by, m.origin, m.reason});
  }
}

void RecorderLogic::on_vehicle(const dds::VehicleDescription& m) {
  if (m.vehicle_id < 1 || m.vehicle_id > kVehicles) return;
  const auto index = static_cast<size_t>(m.vehicle_id - 1);
  laws_[index] = dds::law_of(m, scenario_->control.vehicles[index]);
}

void RecorderLogic::check_the_place() const {
  if (plant_records_to_ == 0 || plant_records_to_ == facts_.incarnation) return;
  throw dds::PlaceTaken(
      dds::taken_message(kRecorder, facts_.run_id, facts_.domain,
                         {dds::Claim::Outcome::kTaken,
                          fmt::format("its plant records to another recorder (incarnation {})", plant_records_to_),
                          "a run has one recorder: give this process another --run-id"}));
}

void RecorderLogic::start(const std::filesystem::path& out) {
  recorder_.emplace(*scenario_, out);
  started_ = std::chrono::steady_clock::now();
}

std::optional<RunOutcome> RecorderLogic::ended_early() const {
  // The plant says why it ended only once the recorder has every state it sent.
  if (const auto gone = transport_->plant_lost()) {
    return RunOutcome::failed("plant", *gone);
  }
  const dds::PeerStatus* plant = transport_->plant();
  if (plant == nullptr) return std::nullopt;
  switch (plant->phase) {
    case dds::Phase::kStopped:
      return RunOutcome::stopped(plant->message);
    case dds::Phase::kInterrupted:
      return RunOutcome::interrupted();
    case dds::Phase::kFailed:
      return RunOutcome::failed("plant", plant->message);
    default:
      return std::nullopt;
  }
}

bool RecorderLogic::plant_done() const {
  const dds::PeerStatus* plant = transport_->plant();
  return plant != nullptr && plant->phase == dds::Phase::kDone;
}

bool RecorderLogic::plant_held() const {
  const dds::PeerStatus* plant = transport_->plant();
  return plant != nullptr && plant->phase == dds::Phase::kPaused;
}

void RecorderLogic::advance() {
  emit_ready_rows();
  if (finished() && !last_row_at_) last_row_at_ = std::chrono::steady_clock::now();
  // Rows reach the file once per batch period: a live run can be followed
  // in trajectory.csv, and a killed recorder loses at most one period's rows.
  if (next_ != flushed_) recorder_->flush();
  flushed_ = next_;
  if (next_ == confirmed_) return;
  confirmed_ = next_;
  transport_->confirm(next_);
}

std::string RecorderLogic::stall(double bound) const {
  return fmt::format("no new step for {} s (have {} of {})", bound, next_, last_step_ + 1);
}

bool RecorderLogic::state_lost(std::int64_t step) const {
  // The plant reports the states it dropped before this recorder confirmed
  // them; some of those may have arrived all the same. One that is still
  // missing when a later state has arrived never will: the plant's stream
  // is in order, and it sends again only the states it kept.
  const bool reported = std::any_of(lost_states_.begin(), lost_states_.end(),
                                    [&](const dds::StepRange& r) { return step >= r.first && step <= r.last; });
  return reported && !pending_states_.contains(step) && pending_states_.upper_bound(step) != pending_states_.end();
}

std::int64_t RecorderLogic::missing_rows() const {
  std::int64_t n = 0;
  for (const dds::StepRange& r : missing_) n += r.last - r.first + 1;
  return n;
}

void RecorderLogic::note_missing(std::int64_t row) {
  if (!missing_.empty() && missing_.back().last + 1 == row) {
    missing_.back().last = row;
  } else {
    missing_.push_back({row, row});
  }
}

void RecorderLogic::emit(const dds::PlantSample& state, const dds::PlantSample& next) {
  recorder_->add(dds::step_record(state, next));
  statistics_.add(state.step, next);
  rejected_commands_ = next.rejected_commands;
}

void RecorderLogic::emit_ready_rows() {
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
    emit(state->second, *next);
    pending_states_.erase(state);
    ++next_;
  }
}

void RecorderLogic::emit_rows_after_gaps() {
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
    emit(it->second, *next);
    next_ = k + 1;
  }
}

nlohmann::json RecorderLogic::recording_json() const {
  nlohmann::json missing_rows = nlohmann::json::array();
  for (const dds::StepRange& m : missing_) missing_rows.push_back({m.first, m.last});
  // From the first state to the last row: the run's own pace, not its
  // start-up or how it ended.
  const auto now = std::chrono::steady_clock::now();
  const double wall =
      std::chrono::duration<double>(last_row_at_.value_or(now) - first_state_at_.value_or(started_)).count();
  const double steps = static_cast<double>(std::max<std::int64_t>(0, next_ - 1));
  const double h = scenario_->simulation.control_period;
  return {{"mode", "run"},
          {"run_id", facts_.run_id},
          {"clock", dds::clock_name(facts_.clock)},
          {"wall_time_s", wall},
          {"steps_per_second", wall > 0.0 ? steps / wall : 0.0},
          {"real_time_factor", wall > 0.0 ? steps * h / wall : 0.0},
          {"control_period_s", h},
          {"rejected_commands", rejected_commands_},
          {"missing_rows", missing_rows},
          {"commands", statistics_.to_json()},
          {"step_lateness",
           facts_.clock == dds::ClockMode::kRealtime ? statistics_.lateness_json() : nlohmann::json(nullptr)}};
}

void RecorderLogic::finish(const RunOutcome& outcome) {
  if (!recorder_ || written_) return;
  written_ = true;
  transport_->drain();  // what is still in the readers
  emit_ready_rows();
  if (outcome.status != RunStatus::kCompleted) emit_rows_after_gaps();
  for (const RunIncident& i : incidents_) recorder_->add_incident(i);
  for (const AppliedEvent& e : applied_) recorder_->add_applied(e);
  for (const RejectedSample& r : rejected_) recorder_->add_rejected(r);
  for (size_t j = 0; j < kVehicles; ++j) recorder_->set_law(j, laws_[j]);
  recorder_->finish(outcome, recording_json());
}

RunOutcome RecorderLogic::complete() {
  transport_->drain();  // what is still in the readers
  emit_ready_rows();
  RunOutcome outcome = RunOutcome::completed();
  if (!finished()) {
    outcome = RunOutcome::failed(
        kRecorder, fmt::format("the plant reported the run done, but this recorder holds the rows up to {} of {}",
                               next_ - 1, last_step_));
  } else if (!missing_.empty()) {  // the plant dropped states this recorder had not confirmed: never a success
    outcome = RunOutcome::failed(kRecorder, fmt::format("the recording misses the rows of steps {} to {} ({} rows): "
                                                        "the plant dropped states before this recorder confirmed them",
                                                        missing_.front().first, missing_.back().last, missing_rows()));
  }
  finish(outcome);
  return outcome;
}

void RecorderLogic::end(dds::Phase phase, const std::exception& why) {
  if (phase == dds::Phase::kInterrupted) return finish(RunOutcome::interrupted());
  finish(dynamic_cast<const dds::WatchdogExpired*>(&why) != nullptr ? RunOutcome::stalled()
                                                                    : RunOutcome::failed(kRecorder, why.what()));
}

}  // namespace barsim::recorder
