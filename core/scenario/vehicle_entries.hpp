// The [[<table>.vehicle]] entries of a scenario file ([world], [control],
// [initial]), each keyed by id 1 or 2.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/model/parameters.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

/// Reads [[name]] entries keyed by id 1 and 2, in id order; every id at most
/// once; read(index, entry) for each, index = id - 1.
template <typename Read>
void for_each_vehicle_entry(TomlTable& parent, std::string_view name, bool require_both, Read&& read) {
  std::vector<TomlTable> entries = parent.array_of_tables(name);
  std::array<std::optional<int>, kVehicles> line_of_id;  ///< set once the id is read
  for (TomlTable& entry : entries) {
    const int id = static_cast<int>(entry.integer("id", std::nullopt, 1, 2));
    if (line_of_id[id - 1]) {
      entry.fail("id", fmt::format("duplicate vehicle id {}: already given at line {}; expected ids 1 and 2 once each",
                                   id, *line_of_id[id - 1]));
    }
    line_of_id[id - 1] = entry.line_of("id");
    read(id - 1, entry);
  }
  if (require_both && (!line_of_id[0] || !line_of_id[1])) {
    parent.fail(name, fmt::format("expected two [[{}]] entries, with id = 1 and id = 2", parent.key_path(name)));
  }
}

}  // namespace barsim
