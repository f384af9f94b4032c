#include "core/sim/run_recorder.hpp"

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

nlohmann::json RunRecorder::finish(const std::string& status, const nlohmann::json& extra) {
  csv_.flush();
  RunSummary s = summary_.finish();
  s.status = status;
  nlohmann::json document = to_json(s);
  document["rows"] = csv_.rows();
  document.update(extra);
  write_json_file(directory_ / "summary.json", document);
  return document;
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
