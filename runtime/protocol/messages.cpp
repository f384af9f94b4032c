#include "runtime/protocol/messages.hpp"

#include <fmt/format.h>

#include <chrono>

namespace barsim::dds {

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool terminal(Phase phase) {
  return phase == Phase::kDone || phase == Phase::kFailed || phase == Phase::kStopped || phase == Phase::kInterrupted;
}

const char* phase_name(Phase phase) {
  switch (phase) {
    case Phase::kLost:
      return "lost";
    case Phase::kStarting:
      return "starting";
    case Phase::kReady:
      return "ready";
    case Phase::kRunning:
      return "running";
    case Phase::kFailed:
      return "failed";
    case Phase::kDone:
      return "done";
    case Phase::kStopped:
      return "stopped";
    case Phase::kInterrupted:
      return "interrupted";
    case Phase::kPaused:
      return "paused";
  }
  return "in an unknown phase";
}

const char* clock_name(ClockMode clock) { return clock == ClockMode::kLockstep ? "lockstep" : "realtime"; }

StepRecord step_record(const PlantSample& state, const PlantSample& next) {
  return StepRecord{state.step,    state.t,        state.x,     {next.held[0].command, next.held[1].command},
                    state.tension, state.residual, state.cables};
}

const char* incident_name(IncidentKind kind) {
  switch (kind) {
    case IncidentKind::kFault:
      return "fault";
    case IncidentKind::kLost:
      return "lost";
    case IncidentKind::kRejoined:
      return "rejoined";
    case IncidentKind::kRefused:
      return "refused";
    case IncidentKind::kRowsLost:
      return "rows lost";
  }
  return "incident";
}

std::string report_name(ReportKind kind) {
  switch (kind) {
    case ReportKind::kSetpoint:
      return "setpoint";
    case ReportKind::kDisturbance:
      return "disturbance";
    case ReportKind::kCommand:
      return "command";
  }
  return fmt::format("kind {}", static_cast<int>(kind));
}

}  // namespace barsim::dds
