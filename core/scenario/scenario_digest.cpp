// A scenario's identity, an FNV-1a digest of its parsed TOML: no equation.

#include "core/scenario/scenario_digest.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <sstream>

namespace barsim {
namespace {

/// Every table of node written as a section: `bar = { mass = 1 }` and
/// `[bar]` with `mass = 1` are the same values.
void expand_inline_tables(toml::node& node) {
  if (toml::table* table = node.as_table()) {
    table->is_inline(false);
    for (auto&& [key, value] : *table) expand_inline_tables(value);
  } else if (toml::array* array = node.as_array()) {
    for (toml::node& element : *array) expand_inline_tables(element);
  }
}

}  // namespace

std::string scenario_digest(const toml::table& root) {
  toml::table values = root;
  expand_inline_tables(values);
  std::ostringstream text;
  text << toml::toml_formatter{values};  // a table's keys in order, one form per value
  constexpr std::uint64_t kOffsetBasis = 0xcbf29ce484222325ULL;
  constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  std::uint64_t hash = kOffsetBasis;
  for (const char c : text.str()) {
    hash ^= static_cast<unsigned char>(c);
    hash *= kPrime;
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace barsim
