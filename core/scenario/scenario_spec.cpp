// What a scenario file says, and the override of its duration; it implements
// no equation.
#include "core/scenario/scenario_spec.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/scenario/toml_reader.hpp"

namespace barsim {
namespace {

constexpr double kMaxSteps = 2e9;

}  // namespace

std::int64_t SimulationSettings::steps() const { return first_step_at(duration, control_period); }

PlantSettings SimulationSettings::plant() const {
  PlantSettings p;
  p.step = control_period;
  p.substeps = substeps;
  p.cables = cables;
  p.seed = seed;
  p.actuators = actuators;
  p.drag = drag;
  p.wind = wind;
  return p;
}

bool SimulationSettings::sensed() const { return !sensing[0].exact() || !sensing[1].exact(); }

std::optional<std::string> steps_problem(const SimulationSettings& s) {
  const double steps = s.duration / s.control_period;  // before any cast to an integer
  if (steps <= kMaxSteps) return std::nullopt;
  return fmt::format("{} s at a control period of {} s is {:.0f} steps: expected at most 2e9", s.duration,
                     s.control_period, steps);
}

void override_duration(ScenarioSpec& spec, double duration) {
  if (!(std::isfinite(duration) && duration > 0.0)) {
    throw ScenarioError(fmt::format("--duration {}: expected a finite duration > 0 s", duration));
  }
  SimulationSettings s = spec.simulation;
  s.duration = duration;
  if (const std::optional<std::string> problem = steps_problem(s)) {
    throw ScenarioError(fmt::format("--duration {}: {}", duration, *problem));
  }
  spec.simulation = s;
}

void override_seed(ScenarioSpec& spec, std::uint64_t seed) {
  if (seed > kMaxSeed) throw ScenarioError(fmt::format("--seed {}: expected an integer in [0, {}]", seed, kMaxSeed));
  spec.simulation.seed = seed;
}

}  // namespace barsim
