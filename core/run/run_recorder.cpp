// Writes a run directory (trajectory.csv, events.csv, summary.json,
// scenario.toml) from step records: no equation.

#include "core/run/run_recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "core/model/units.hpp"

namespace barsim {
namespace {

std::filesystem::path created(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  return directory;
}

/// A label as a quoted CSV field.
std::string quoted(std::string text) {
  std::replace(text.begin(), text.end(), '"', '\'');
  return "\"" + text + "\"";
}

std::string vehicle_target(int vehicle) { return vehicle == 0 ? "" : fmt::format("vehicle{}", vehicle); }

}  // namespace

RunRecorder::RunRecorder(const Scenario& scenario, const std::filesystem::path& directory)
    : scenario_(&scenario),
      directory_(created(directory)),
      csv_(directory_ / "trajectory.csv", scenario.simulation.sensed()),
      rows_(scenario),
      summary_(scenario) {
  std::error_code error;
  const std::filesystem::path copy = directory_ / "scenario.toml";
  if (std::filesystem::is_regular_file(scenario.source, error) &&
      !std::filesystem::equivalent(scenario.source, copy, error)) {
    std::filesystem::copy_file(scenario.source, copy, std::filesystem::copy_options::overwrite_existing);
  }
}

void RunRecorder::add(const StepRecord& record) {
  line_.clear();
  if (rows_.append(record, line_)) csv_.write_row(std::string_view(line_.data(), line_.size()));
  summary_.add(record);
}

void RunRecorder::add_incident(const RunIncident& incident) {
  summary_.add_incident(incident);
  incidents_.push_back(incident);
}

void RunRecorder::add_applied(const AppliedEvent& e) {
  summary_.add_applied(e);
  applied_.push_back(e);
}

void RunRecorder::add_rejected(const RejectedSample& r) {
  summary_.add_rejected(r);
  rejected_.push_back(r);
}

nlohmann::json RunRecorder::finish(RunOutcome outcome, const nlohmann::json& extra) {
  // Rows that could not reach trajectory.csv fail the run; the rest of the
  // directory is still written, saying so.
  std::optional<std::runtime_error> lost_rows;
  try {
    csv_.flush();
  } catch (const std::runtime_error& e) {
    lost_rows = e;
  }
  for (const RunIncident& i : outcome.incidents) add_incident(i);
  write_events_csv(directory_ / "events.csv", *scenario_, EventLog{incidents_, applied_, rejected_, summary_.cables()});
  const bool completed = outcome.status == RunStatus::kCompleted;
  if (lost_rows && outcome.status != RunStatus::kFailed) {
    outcome = RunOutcome::failed(std::nullopt, lost_rows->what());
  }
  RunSummary s = summary_.finish();
  outcome.incidents = std::move(s.outcome.incidents);  // every incident, the outcome's among them
  s.outcome = std::move(outcome);
  nlohmann::json document = to_json(s);
  document["rows"] = csv_.rows();
  document.update(extra);
  write_json_file(directory_ / "summary.json", document);
  if (lost_rows && completed) throw *lost_rows;  // not a success
  return document;
}

std::string incident_row(const RunIncident& i, const std::string& by) {
  return fmt::format("{},{},,{},,,,,,,{},,{},{},", i.t, i.kind, quoted(i.message), vehicle_target(i.vehicle), i.step,
                     by);
}

void write_events_csv(const std::filesystem::path& path, const Scenario& scenario, const EventLog& log) {
  const double h = scenario.simulation.control_period;
  const auto at_step = [h](std::int64_t step) { return static_cast<double>(step) * h; };
  std::vector<std::pair<double, std::string>> rows;
  for (const SetpointEvent& e : scenario.setpoints) {
    const Vector3& p = e.setpoint.p_W;
    rows.emplace_back(
        e.time, fmt::format("{},setpoint,{},{},{},{},{},{},{},,,,{},supervisor,{}", e.time, e.sequence, quoted(e.label),
                            p(0), p(1), p(2), e.setpoint.yaw * kDegreesPerRadian, e.setpoint.pitch * kDegreesPerRadian,
                            first_step_at(e.time, h), e.setpoint.normal_force));
  }
  const char* targets[] = {"bar", "vehicle1", "vehicle2"};
  for (const DisturbanceEvent& e : scenario.disturbances) {
    rows.emplace_back(e.time, fmt::format("{},disturbance,{},{},{},{},{},,,{},{},{},{},supervisor,", e.time, e.sequence,
                                          quoted(e.label), e.force(0), e.force(1), e.force(2), e.duration,
                                          targets[static_cast<int>(e.target)], e.bar_offset, first_step_acting(e, h)));
  }
  for (const RunIncident& i : log.incidents) rows.emplace_back(i.t, incident_row(i, "plant"));
  for (const AppliedEvent& a : log.applied) {
    rows.emplace_back(
        at_step(a.step),
        fmt::format("{},applied,{},{},,,,,,,,,{},{},", at_step(a.step), a.sequence,
                    quoted(fmt::format("{} {} applied by {} ({})", a.kind, a.sequence, a.by, a.origin)), a.step, a.by));
  }
  for (const RejectedSample& r : log.rejected) {
    rows.emplace_back(
        at_step(r.step),
        fmt::format("{},rejected,{},{},,,,,,,,,{},{},", at_step(r.step), r.sequence,
                    quoted(fmt::format("{} refused by {} ({}): {}", r.kind, r.by, r.origin, r.reason)), r.step, r.by));
  }
  for (const CableLogEntry& c : log.cables.log()) {
    const CableEvent& e = c.event;
    rows.emplace_back(
        e.t, fmt::format("{},{},,{},,,,,,,{},,{},plant,", e.t, e.kind == CableEventKind::kSlack ? "slack" : "snap",
                         quoted(cable_event_text(e)), vehicle_target(e.cable + 1), c.step));
  }
  if (const std::int64_t more = log.cables.log_truncated(); more > 0) {
    const double t = log.cables.first_unlisted();
    rows.emplace_back(t, fmt::format("{},cable_events,,{},,,,,,,,,,plant,", t,
                                     quoted(fmt::format("{} more slack and snap events from here on are not listed "
                                                        "(summary.json's cables counts every one)",
                                                        more))));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::ofstream out(path);
  out << "time,kind,sequence,label,x,y,z,yaw_deg,pitch_deg,duration,target,bar_offset,step,by,normal_force\n";
  for (const auto& row : rows) out << row.second << '\n';
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& document) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary);
    out << document.dump(2) << '\n';
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", temporary.string()));
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace barsim
