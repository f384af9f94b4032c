// Reading a scenario file (TOML, docs/scenario.md) into what it says
// (scenario_spec.hpp), every value checked once: errors are ScenarioError
// naming the file, line, key, value and what was expected.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/scenario/scenario_spec.hpp"

namespace barsim {

/// The file's spec; throws ScenarioError (also when the file cannot be read).
ScenarioSpec read_scenario(const std::filesystem::path& path);

/// The spec of a file's text; source names it in messages.
ScenarioSpec read_scenario_text(std::string_view text, const std::string& source);

/// The TOML document of a scenario file; throws ScenarioError on a syntax error.
toml::table parse_scenario_toml(std::string_view text, const std::string& source);

/// The spec those tables describe (for callers that change a scenario's
/// numbers before it is read, as barsim map does, with every check of the file).
ScenarioSpec read_scenario_table(const toml::table& root, const std::string& source);

}  // namespace barsim
