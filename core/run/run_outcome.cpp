// How a run ended, as one value written into summary.json and read back:
// it implements no equation.
#include "core/run/run_outcome.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>

namespace barsim {
namespace {

constexpr std::array kStatuses{RunStatus::kCompleted, RunStatus::kFailed, RunStatus::kStopped, RunStatus::kInterrupted,
                               RunStatus::kStalled};

/// The status a summary.json word names.
RunStatus status_named(const std::string& word) {
  for (const RunStatus s : kStatuses) {
    if (word == status_name(s)) return s;
  }
  throw std::runtime_error(fmt::format(
      "summary.json: \"status\" is \"{}\"; expected completed, failed, stopped, interrupted or stalled", word));
}

/// The value of key in document, which must be of the JSON type `is` checks ("a string").
const nlohmann::json& member(const nlohmann::json& document, const char* key, bool (nlohmann::json::*is)() const,
                             const char* expected) {
  const auto it = document.find(key);
  if (it == document.end() || !((*it).*is)()) {
    throw std::runtime_error(fmt::format("summary.json: \"{}\" is {}; expected {}", key,
                                         it == document.end() ? "missing" : it->dump(), expected));
  }
  return *it;
}

/// A string or null (read as empty or none).
std::optional<std::string> optional_string(const nlohmann::json& document, const char* key) {
  const auto it = document.find(key);
  if (it != document.end() && it->is_null()) return std::nullopt;
  return member(document, key, &nlohmann::json::is_string, "a string or null").get<std::string>();
}

RunIncident incident_from_json(const nlohmann::json& i) {
  return RunIncident{i.at("step").get<std::int64_t>(), i.at("t").get<double>(),
                     i.at("kind").get<std::string>(),  i.at("vehicle").get<int>(),
                     i.at("latency_s").get<double>(),  i.at("message").get<std::string>()};
}

}  // namespace

nlohmann::json incident_json(const RunIncident& i) {
  return {{"step", i.step},      {"t", i.t}, {"kind", i.kind}, {"vehicle", i.vehicle}, {"latency_s", i.latency},
          {"message", i.message}};
}

const char* status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kStopped:
      return "stopped";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kStalled:
      return "stalled";
  }
  return "?";
}

std::string status_text(const RunOutcome& outcome) {
  const char* word = status_name(outcome.status);
  return outcome.reason.empty() ? std::string(word) : fmt::format("{}: {}", word, outcome.reason);
}

nlohmann::json to_json(const RunOutcome& outcome) {
  nlohmann::json incidents = nlohmann::json::array();
  for (const RunIncident& i : outcome.incidents) incidents.push_back(incident_json(i));
  return {{"status", status_name(outcome.status)},
          {"failed_process", outcome.failed_process ? nlohmann::json(*outcome.failed_process) : nlohmann::json()},
          {"reason", outcome.reason.empty() ? nlohmann::json() : nlohmann::json(outcome.reason)},
          {"incidents", incidents}};
}

RunOutcome outcome_from_json(const nlohmann::json& summary) {
  RunOutcome outcome{
      status_named(member(summary, "status", &nlohmann::json::is_string, "a status word").get<std::string>()),
      optional_string(summary, "failed_process"),
      optional_string(summary, "reason").value_or(""),
      {}};
  for (const nlohmann::json& i : member(summary, "incidents", &nlohmann::json::is_array, "an array")) {
    outcome.incidents.push_back(incident_from_json(i));
  }
  return outcome;
}

}  // namespace barsim
