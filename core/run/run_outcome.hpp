// How a run ended, made once by whoever ends it (the recorder, barsim sim,
// barsim run) and carried as a value: a status word, the process that failed,
// the reason and the incidents. summary.json holds it in its "status",
// "failed_process", "reason" and "incidents" keys (docs/runtime.md, "The run
// directory"), written by to_json and read back by outcome_from_json only, so
// that no program parses an outcome out of a sentence.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace barsim {

/// Something that happened to the run rather than in the timeline: a
/// physical fault, a vehicle lost or rejoined, an agent refused.
struct RunIncident {
  std::int64_t step = 0;
  double t = 0.0;        ///< sim time [s]
  std::string kind;      ///< "fault", "lost", "rejoined", "refused", "rows lost"; "died" (barsim run)
  int vehicle = 0;       ///< 1 or 2, 0 when not about a vehicle
  double latency = 0.0;  ///< detection latency [s] (lost), else 0
  std::string message;
  bool operator==(const RunIncident&) const = default;
};
/// An incident as summary.json lists it.
nlohmann::json incident_json(const RunIncident& incident);

enum class RunStatus {
  kCompleted,    ///< the run went to its last step and every row is recorded
  kFailed,       ///< a process failed, or the recording is not whole: the reason says why
  kStopped,      ///< the physics stopped it early (a slack cable): the reason says how
  kInterrupted,  ///< a signal stopped it
  kStalled,      ///< the recorder saw no new row within its bound
};
/// The status word of summary.json: "completed", "failed", "stopped", "interrupted", "stalled".
const char* status_name(RunStatus status);

struct RunOutcome {
  RunStatus status = RunStatus::kCompleted;
  /// The process that failed ("plant", "recorder", "agent 2", as barsim run
  /// names its children), when one did: failed runs only, and not always
  /// (rows that could not be written in barsim sim, a run that made no progress).
  std::optional<std::string> failed_process;
  std::string reason;  ///< why it failed or stopped; empty for the other statuses
  std::vector<RunIncident> incidents;

  bool operator==(const RunOutcome&) const = default;

  static RunOutcome completed() { return {}; }
  /// process: the one that failed, if known.
  static RunOutcome failed(std::optional<std::string> process, std::string reason) {
    return {RunStatus::kFailed, std::move(process), std::move(reason), {}};
  }
  static RunOutcome stopped(std::string reason) { return {RunStatus::kStopped, std::nullopt, std::move(reason), {}}; }
  static RunOutcome interrupted() { return {RunStatus::kInterrupted, std::nullopt, "", {}}; }
  static RunOutcome stalled() { return {RunStatus::kStalled, std::nullopt, "", {}}; }
};

/// The outcome as one line: the status word, then ": reason" when there is
/// one ("failed: the plant (4290@host) is gone: ..."), as barsim run prints it.
std::string status_text(const RunOutcome& outcome);

/// summary.json's keys of the outcome: "status", "failed_process" (null
/// unless known), "reason" (null unless failed or stopped) and "incidents".
nlohmann::json to_json(const RunOutcome& outcome);
/// The outcome of a summary.json document (to_json's keys; the others are
/// ignored). Throws std::runtime_error naming the key and what was expected
/// when one is missing or malformed.
RunOutcome outcome_from_json(const nlohmann::json& summary);

}  // namespace barsim
