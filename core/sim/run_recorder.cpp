#include "core/sim/run_recorder.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace barsim {
namespace {

std::filesystem::path created(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  return directory;
}

}  // namespace

RunRecorder::RunRecorder(const Scenario& scenario, const std::filesystem::path& directory)
    : scenario_(&scenario),
      directory_(created(directory)),
      csv_(directory_ / "trajectory.csv"),
      summary_(scenario),
      last_step_(scenario.simulation.steps()) {}

void RunRecorder::add(const StepRecord& record) {
  if (is_recorded_step(record.step, last_step_, scenario_->simulation.record_every)) csv_.write(record);
  summary_.add(record);
}

void RunRecorder::add_event(const SetpointEvent& e) {
  summary_.add_event(e);
  setpoints_.push_back(e);
}

void RunRecorder::add_event(const DisturbanceEvent& e) {
  summary_.add_event(e);
  disturbances_.push_back(e);
}

void RunRecorder::add_incident(const RunIncident& incident) {
  summary_.add_incident(incident);
  incidents_.push_back(incident);
}

nlohmann::json RunRecorder::finish(const std::string& status, const nlohmann::json& extra) {
  csv_.flush();
  write_events_csv(directory_ / "events.csv", setpoints_, disturbances_, incidents_);
  RunSummary s = summary_.finish();
  s.status = status;
  nlohmann::json document = to_json(s);
  document["rows"] = csv_.rows();
  document.update(extra);
  write_json_file(directory_ / "summary.json", document);
  return document;
}

void write_events_csv(const std::filesystem::path& path, const std::vector<SetpointEvent>& setpoints,
                      const std::vector<DisturbanceEvent>& disturbances, const std::vector<RunIncident>& incidents) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::vector<std::pair<double, std::string>> rows;
  for (const SetpointEvent& e : setpoints) {
    const Vector3& p = e.setpoint.p_W;
    rows.emplace_back(e.time, fmt::format("{},setpoint,{},\"{}\",{},{},{},{},{},,,", e.time, e.sequence, e.label,
                                          p(0), p(1), p(2), e.setpoint.yaw * kDeg, e.setpoint.pitch * kDeg));
  }
  const char* targets[] = {"bar", "vehicle1", "vehicle2"};
  for (const DisturbanceEvent& e : disturbances) {
    rows.emplace_back(e.time, fmt::format("{},disturbance,{},\"{}\",{},{},{},,,{},{},{}", e.time, e.sequence,
                                          e.label, e.force(0), e.force(1), e.force(2), e.duration,
                                          targets[static_cast<int>(e.target)], e.bar_offset));
  }
  for (const RunIncident& i : incidents) {
    std::string message = i.message;
    std::replace(message.begin(), message.end(), '"', '\'');
    rows.emplace_back(i.t, fmt::format("{},{},,\"{}\",,,,,,,{},", i.t, i.kind, message,
                                       i.vehicle == 0 ? "" : fmt::format("vehicle{}", i.vehicle)));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::ofstream out(path);
  out << "time,kind,sequence,label,x,y,z,yaw_deg,pitch_deg,duration,target,bar_offset\n";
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
