// A compiled scenario: what a scenario file says (scenario_spec.hpp, read by
// scenario_reader.hpp) with both vehicles' controllers designed, as one
// value that nothing changes after compile_scenario(). Every process reads
// the same file and takes the part it needs; a caller that changes a value
// (--duration) changes the spec and compiles it.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/control/control_law.hpp"
#include "core/control/controller_design.hpp"
#include "core/control/gain_design.hpp"
#include "core/model/parameters.hpp"
#include "core/scenario/scenario_spec.hpp"
#include "core/scenario/toml_reader.hpp"
#include "core/scenario/verdict_settings.hpp"
#include "core/sim/plant.hpp"
#include "core/sim/timeline.hpp"

namespace barsim {

struct ControlSettings {
  GainMode mode = GainMode::kDesigned;
  BaseGains base;                                        ///< the [control] gains (designed mode)
  std::array<ControllerParameters, kVehicles> vehicles;  ///< what each vehicle's law uses
};

/// Every member is const: a Scenario is copied, never changed.
struct Scenario {
  const std::string source;  ///< file name, for messages
  const std::string name;
  const std::string description;
  const Model model;     ///< the world: what the plant integrates
  const Model believed;  ///< what the controllers are designed for and use ([control.believed])
  const ControlSettings control;
  const SimulationSettings simulation;
  const double analysis_lambda;
  const InitialCondition initial;
  const std::vector<SetpointEvent> setpoints;  ///< sorted by time; the first at t = 0
  const std::vector<DisturbanceEvent> disturbances;
  const std::string digest;       ///< of the file's values (scenario_digest.hpp): two processes of a run compare theirs
  const VerdictSettings verdict;  ///< the bands and window of summary.json's verdicts
};

/// The spec with its controllers designed (core/control/controller_design.hpp).
Scenario compile_scenario(const ScenarioSpec& spec);

/// compile_scenario(read_scenario(path)); throws ScenarioError naming the
/// file, line, key, value and what was expected.
Scenario load_scenario(const std::filesystem::path& path);

/// The same with [simulation] duration set to `duration` when given
/// (--duration: override_duration()), and the seed to `seed` (--seed:
/// override_seed()).
Scenario load_scenario(const std::filesystem::path& path, std::optional<double> duration,
                       std::optional<std::uint64_t> seed = std::nullopt);

/// compile_scenario(read_scenario_text(text, source)).
Scenario parse_scenario(std::string_view text, const std::string& source);

/// The initial closed-loop state: the mechanical part on the manifold of
/// its taut cables (projected), the cables' initial modes and each vehicle's
/// onboard state.
struct InitialState {
  MechanicalState x;
  std::array<bool, kVehicles> taut{true, true};  ///< false: [initial] cable_extent < 1, slack at the start
  std::array<Vector3, kVehicles> r;
  std::array<double, kVehicles> xi;
};
InitialState initial_state(const Scenario& scenario);

}  // namespace barsim
