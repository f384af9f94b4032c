// Scenarios that differ from one file by a few numbers named by key
// (`world.vehicle[2].mass`, `control.k_r`): the points of a stability map.
// Each variant is read with every check of the file, so a value the file
// could not hold is refused the same way.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "core/scenario/scenario.hpp"

namespace barsim {

/// A key of the file and the number to give it. A key is a dotted path of
/// tables (`control.k_r`); `name[N]` or `name.N` picks the entry of an array
/// of tables whose `id` is N (`world.vehicle[2].mass`, `world.vehicle.2.mass`).
using KeyValue = std::pair<std::string, double>;
/// A key and any TOML value to give it (a number, a string, a boolean, an array).
using KeyNode = std::pair<std::string, const toml::node*>;

class ScenarioVariation {
 public:
  /// Reads the file; throws ScenarioError.
  explicit ScenarioVariation(const std::filesystem::path& path);
  /// A file's text; source names it in messages (and in the scenarios made).
  ScenarioVariation(std::string_view text, std::string source);

  /// The file's own value of a key, or nothing when the file leaves it (or
  /// its table) to the default. Throws ScenarioError when the path names an
  /// entry the file does not have, or the value is not a number.
  std::optional<double> value(const std::string& key) const;

  /// The scenario with each key set. Throws ScenarioError for a key the
  /// scenario does not have (unknown key) or a value it refuses.
  Scenario with(const std::vector<KeyValue>& values) const;

  /// The file's own value of a key, any type; null when the file leaves it
  /// out. Throws as value() for a path naming an entry the file lacks.
  const toml::node* value_node(const std::string& key) const;
  /// The file's tables with each key set (tables created as needed), not yet read.
  toml::table table_with(const std::vector<KeyNode>& values) const;
  /// The scenario those tables describe, read with every check of the file.
  Scenario scenario_of(const toml::table& root) const;

  const std::string& source() const { return source_; }

 private:
  toml::table root_;
  std::string source_;
};

}  // namespace barsim
