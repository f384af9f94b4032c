// Reads a file's [timeline] table; it implements no equation (F* from
// normal_force_ratio is companion eq. 104's definition).
#include "core/scenario/timeline_reader.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/model/equilibrium.hpp"
#include "core/scenario/setpoint_pose.hpp"
#include "core/sim/event_limits.hpp"

namespace barsim {
namespace {

/// Refuses an event outside the limits of core/sim/event_limits.hpp, naming its key.
void check_event(TomlTable& t, const std::optional<EventProblem>& problem) {
  if (problem) t.fail_value(problem->key, fmt::format("{} ({})", problem->expected, problem->what));
}

/// F* [N] from normal_force, or from normal_force_ratio r = F* / (m g / 2)
/// (companion eq. 104); 0 when neither is given.
double read_normal_force(TomlTable& t, const Model& model) {
  if (t.has("normal_force") && t.has("normal_force_ratio")) {
    t.fail("normal_force_ratio", "conflicts with normal_force: give one of the two");
  }
  const double ratio = t.number("normal_force_ratio", 0.0, NumberRange::any());
  const double force = t.number("normal_force", 0.0, NumberRange::any());
  return t.has("normal_force_ratio") ? ratio * model.m() * model.g() / 2.0 : force;
}

/// The [[timeline.<kind>]] tables; more than a run may have are refused.
std::vector<TomlTable> events_of(TomlTable& timeline, std::string_view kind) {
  std::vector<TomlTable> tables = timeline.array_of_tables(kind);
  if (tables.size() > kMaxEventsOfAKind) {
    timeline.fail(kind, fmt::format("{} {}s: expected at most {} (a run's limit on each kind of event)", tables.size(),
                                    kind, kMaxEventsOfAKind));
  }
  return tables;
}

/// The entries in time order: stable, so that entries with equal times keep their file order.
std::vector<size_t> time_order(const std::vector<SetpointEvent>& events) {
  std::vector<size_t> order(events.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return events[a].time < events[b].time; });
  return order;
}

}  // namespace

std::vector<SetpointEvent> read_setpoints(TomlTable& timeline, const Model& model, double run_end) {
  std::vector<TomlTable> tables = events_of(timeline, "setpoint");
  std::vector<SetpointEvent> events(tables.size());
  std::vector<PoseEntry> poses;
  for (size_t k = 0; k < tables.size(); ++k) {
    events[k].time = tables[k].number("time", std::nullopt, NumberRange::non_negative());
    poses.push_back(read_pose(tables[k]));
  }
  // A relative pose is relative to the setpoint before it in time.
  const std::vector<size_t> order = time_order(events);
  for (size_t k = 0; k < order.size(); ++k) {
    const PoseSetpoint* before = k == 0 ? nullptr : &events[order[k - 1]].setpoint;
    events[order[k]].setpoint = resolve_pose(tables[order[k]], poses[order[k]], before);
  }
  for (size_t k = 0; k < tables.size(); ++k) {
    TomlTable& t = tables[k];
    SetpointEvent& e = events[k];
    const bool by_ratio = t.has("normal_force_ratio");
    e.setpoint.normal_force = read_normal_force(t, model);
    e.label = t.text("label", "", {});
    if (std::optional<EventProblem> problem = setpoint_problem(e, run_end)) {
      problem->key = given_key(poses[k], problem->key);
      check_event(t, problem);
    }
    if (const auto problem = equilibrium_problem(model, e.setpoint)) {
      t.fail(by_ratio ? "normal_force_ratio" : "normal_force", *problem);
    }
    t.reject_unknown_keys();
  }
  std::vector<SetpointEvent> out;
  for (size_t k : order) out.push_back(events[k]);
  if (out.empty()) out.push_back(SetpointEvent{});
  if (out.front().time != 0.0) {
    timeline.fail("setpoint",
                  fmt::format("the earliest setpoint is at time = {} s: expected one at time = 0", out.front().time));
  }
  for (size_t k = 0; k < out.size(); ++k) out[k].sequence = static_cast<std::uint32_t>(k + 1);
  return out;
}

std::vector<DisturbanceEvent> read_disturbances(TomlTable& timeline, double run_end) {
  std::vector<DisturbanceEvent> out;
  for (TomlTable& t : events_of(timeline, "disturbance")) {
    DisturbanceEvent e;
    e.time = t.number("time", std::nullopt, NumberRange::non_negative());
    e.duration = t.number("duration", std::nullopt, NumberRange::positive());
    const std::string target = t.text("target", std::nullopt, {"bar", "vehicle1", "vehicle2"});
    e.target = target == "bar"        ? DisturbanceTarget::kBar
               : target == "vehicle1" ? DisturbanceTarget::kVehicle1
                                      : DisturbanceTarget::kVehicle2;
    e.force = t.vector3("force", std::nullopt);
    if (e.target == DisturbanceTarget::kBar) {
      e.bar_offset = t.number("bar_offset", 0.0, NumberRange::any());
    } else if (t.has("bar_offset")) {
      t.fail("bar_offset", "only a disturbance with target = \"bar\" has a bar_offset");
    }
    e.label = t.text("label", "", {});
    check_event(t, disturbance_problem(e, run_end));
    t.reject_unknown_keys();
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  for (size_t k = 0; k < out.size(); ++k) out[k].sequence = static_cast<std::uint32_t>(k + 1);
  return out;
}

}  // namespace barsim
