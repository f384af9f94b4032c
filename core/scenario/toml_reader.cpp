// Reads a TOML table key by key with validation and messages naming file, line,
// key and value: no equation.

#include "core/scenario/toml_reader.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace barsim {
namespace {

/// The value as a user wrote it: true, 2.0, -2.22, "text", [1.2, 3].
std::string render(const toml::node& node) {
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* i = node.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = node.as_floating_point()) {
    std::string text = fmt::format("{}", f->get());  // shortest form that reads back the same
    if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* s = node.as_string()) return fmt::format("\"{}\"", s->get());
  if (const auto* a = node.as_array()) {
    std::vector<std::string> items;
    for (const toml::node& item : *a) items.push_back(render(item));
    return fmt::format("[{}]", fmt::join(items, ", "));
  }
  if (node.is_table()) return "{table}";
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });  // dates and times
  return out.str();
}

/// Optimal string alignment distance: insertions, deletions, substitutions
/// and transpositions of adjacent characters each cost 1.
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

std::optional<double> as_number(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

}  // namespace

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = low_inclusive ? v >= low : v > low;
  const bool below = high_inclusive ? v <= high : v < high;
  return above && below;
}

std::string NumberRange::describe() const {
  const bool has_low = std::isfinite(low), has_high = std::isfinite(high);
  if (!has_low && !has_high) return "a finite number";
  if (has_low && !has_high) return fmt::format("a finite number {} {}", low_inclusive ? ">=" : ">", low);
  if (!has_low) return fmt::format("a finite number {} {}", high_inclusive ? "<=" : "<", high);
  return fmt::format("a number in {}{}, {}{}", low_inclusive ? "[" : "(", low, high, high_inclusive ? "]" : ")");
}

TomlTable::TomlTable(const toml::table& table, std::string path, std::shared_ptr<const std::string> file)
    : table_(&table), path_(std::move(path)), file_(std::move(file)) {}

bool TomlTable::has(std::string_view key) const { return table_->contains(key); }

std::string TomlTable::missing(std::string_view key, std::string_view expected) const {
  std::string hint;
  for (const auto& [present, node] : *table_) {
    if (known_.contains(present.str())) continue;
    if (nearest_key(present.str(), {std::string(key)}) == key) {
      hint = fmt::format("; found {} at line {}: a misspelling of {}?", present.str(), node.source().begin.line, key);
      break;
    }
  }
  return fmt::format("{}: missing required key {} (expected {}){}", location(line()), key_path(key), expected, hint);
}

const toml::node* TomlTable::lookup(std::string_view key) {
  known_.emplace(key);
  return table_->get(key);
}

void TomlTable::accept(std::string_view key) { known_.emplace(key); }

std::string TomlTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

int TomlTable::line() const { return static_cast<int>(table_->source().begin.line); }

int TomlTable::line_of(std::string_view key) const {
  const toml::node* node = table_->get(key);
  return node != nullptr ? static_cast<int>(node->source().begin.line) : line();
}

std::string TomlTable::location(int line) const { return line > 0 ? fmt::format("{}:{}", *file_, line) : *file_; }

void TomlTable::fail(std::string_view key, std::string_view message) const {
  throw ScenarioError(fmt::format("{}: {}: {}", location(line_of(key)), key_path(key), message));
}

void TomlTable::fail_value(std::string_view key, std::string_view expected) const {
  const toml::node* node = table_->get(key);
  throw ScenarioError(fmt::format("{}: {} = {} is invalid: expected {}", location(line_of(key)), key_path(key),
                                  node != nullptr ? render(*node) : "(missing)", expected));
}

double TomlTable::number(std::string_view key, std::optional<double> fallback, const NumberRange& range) {
  const toml::node* node = lookup(key);
  if (node == nullptr) {
    if (fallback) return *fallback;
    throw ScenarioError(missing(key, range.describe()));
  }
  const std::optional<double> value = as_number(*node);
  if (!value || !range.contains(*value)) fail_value(key, range.describe());
  return *value;
}

std::int64_t TomlTable::integer(std::string_view key, std::optional<std::int64_t> fallback, std::int64_t low,
                                std::int64_t high) {
  const toml::node* node = lookup(key);
  const std::string expected = fmt::format("an integer in [{}, {}]", low, high);
  if (node == nullptr) {
    if (fallback) return *fallback;
    throw ScenarioError(missing(key, expected));
  }
  const auto* i = node->as_integer();
  if (i == nullptr || i->get() < low || i->get() > high) fail_value(key, expected);
  return i->get();
}

std::string TomlTable::text(std::string_view key, std::optional<std::string> fallback,
                            const std::vector<std::string>& allowed) {
  const toml::node* node = lookup(key);
  std::string expected = "a string";
  if (!allowed.empty()) expected = fmt::format("one of \"{}\"", fmt::join(allowed, "\", \""));
  if (node == nullptr) {
    if (fallback) return *fallback;
    throw ScenarioError(missing(key, expected));
  }
  const auto* s = node->as_string();
  if (s == nullptr) fail_value(key, expected);
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end()) {
    fail_value(key, expected);
  }
  return s->get();
}

std::optional<Vector3> TomlTable::optional_vector3(std::string_view key) {
  accept(key);
  if (!has(key)) return std::nullopt;
  return vector3(key, std::nullopt);
}

Vector3 TomlTable::vector3(std::string_view key, std::optional<Vector3> fallback) {
  const toml::node* node = lookup(key);
  const char* expected = "an array of 3 finite numbers, e.g. [0.0, 0.0, 1.0]";
  if (node == nullptr) {
    if (fallback) return *fallback;
    throw ScenarioError(missing(key, expected));
  }
  const auto* a = node->as_array();
  if (a == nullptr || a->size() != 3) fail_value(key, expected);
  Vector3 out;
  for (size_t k = 0; k < 3; ++k) {
    const std::optional<double> v = as_number(*a->get(k));
    if (!v || !std::isfinite(*v)) fail_value(key, expected);
    out(static_cast<Eigen::Index>(k)) = *v;
  }
  return out;
}

std::vector<double> TomlTable::number_array(std::string_view key, std::size_t count,
                                            std::optional<std::vector<double>> fallback, const NumberRange& range) {
  const toml::node* node = lookup(key);
  const std::string expected = fmt::format("an array of {} numbers, each {}", count, range.describe());
  if (node == nullptr) {
    if (fallback) return *fallback;
    throw ScenarioError(missing(key, expected));
  }
  const auto* a = node->as_array();
  if (a == nullptr || a->size() != count) fail_value(key, expected);
  std::vector<double> out;
  for (const toml::node& item : *a) {
    const std::optional<double> v = as_number(item);
    if (!v || !range.contains(*v)) fail_value(key, expected);
    out.push_back(*v);
  }
  return out;
}

std::optional<TomlTable> TomlTable::table(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  const auto* t = node->as_table();
  if (t == nullptr) fail_value(key, fmt::format("a table [{}]", key_path(key)));
  return TomlTable(*t, key_path(key), file_);
}

std::vector<TomlTable> TomlTable::array_of_tables(std::string_view key) {
  std::vector<TomlTable> out;
  const toml::node* node = lookup(key);
  if (node == nullptr) return out;
  const auto* a = node->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    fail_value(key, fmt::format("an array of tables [[{}]]", key_path(key)));
  for (size_t k = 0; k < a->size(); ++k) {
    out.emplace_back(*a->get(k)->as_table(), fmt::format("{}[{}]", key_path(key), k), file_);
  }
  return out;
}

void TomlTable::reject_unknown_keys() const {
  const std::vector<std::string> candidates(known_.begin(), known_.end());
  for (const auto& [key, node] : *table_) {
    if (known_.contains(key.str())) continue;
    const std::string suggestion = nearest_key(key.str(), candidates);
    const std::string hint = suggestion.empty() ? fmt::format("valid keys here: {}", fmt::join(candidates, ", "))
                                                : fmt::format("did you mean '{}'?", suggestion);
    throw ScenarioError(fmt::format("{}: unknown key {} in [{}]; {}",
                                    location(static_cast<int>(node.source().begin.line)), key_path(key.str()),
                                    path_.empty() ? "top level" : path_, hint));
  }
}

std::string nearest_key(std::string_view key, const std::vector<std::string>& candidates) {
  std::string best;
  // Within 1 edit for keys of up to 3 characters, else max(2, |key| / 3).
  size_t best_distance = (key.size() <= 3 ? 1 : std::max<size_t>(2, key.size() / 3)) + 1;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(key, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

}  // namespace barsim
