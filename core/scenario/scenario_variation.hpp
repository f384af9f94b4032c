// Scenarios that differ from one file by a few numbers named by key
// (`world.vehicle[2].mass`, `control.k_r`): the points of a stability map.
// Each variant is read with every check of the file, so a value the file
// could not hold is refused the same way.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "core/scenario/scenario.hpp"

namespace barsim {

/// A key of the file and the number to give it. A key is a dotted path of
/// tables (`control.k_r`); `name[N]` picks the entry of an array of tables
/// whose `id` is N (`world.vehicle[2].mass`).
using KeyValue = std::pair<std::string, double>;

class ScenarioVariation {
 public:
  /// Reads the file; throws ScenarioError.
  explicit ScenarioVariation(const std::filesystem::path& path);

  /// The file's own value of a key, or nothing when the file leaves it (or
  /// its table) to the default. Throws ScenarioError when the path names an
  /// entry the file does not have, or the value is not a number.
  std::optional<double> value(const std::string& key) const;

  /// The scenario with each key set. Throws ScenarioError for a key the
  /// scenario does not have (unknown key) or a value it refuses.
  Scenario with(const std::vector<KeyValue>& values) const;

  const std::string& source() const { return source_; }

 private:
  toml::table root_;
  std::string source_;
};

}  // namespace barsim
