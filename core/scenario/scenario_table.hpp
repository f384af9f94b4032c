// A scenario from its TOML tables: for callers that change a scenario's
// numbers before it is read (barsim map), with every check of the file.
#pragma once

#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/scenario/scenario.hpp"

namespace barsim {

/// The TOML document of a scenario file; throws ScenarioError on a syntax error.
toml::table parse_scenario_toml(std::string_view text, const std::string& source);

/// The scenario those tables describe (parse_scenario without the text).
Scenario parse_scenario_table(const toml::table& root, const std::string& source);

}  // namespace barsim
