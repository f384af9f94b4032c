// Reading a TOML table key by key with validation: every value is checked
// once, errors name the file, line, key, value and what was expected, and
// keys nobody asked for are reported with the nearest valid key.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/model/linalg.hpp"

namespace barsim {

/// A scenario that cannot be used; what() says where and why.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Admissible values of a number, and how to say so.
struct NumberRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_inclusive = true;
  bool high_inclusive = true;
  static NumberRange any() { return {}; }
  static NumberRange positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static NumberRange non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static NumberRange between(double lo, double hi) { return {lo, hi, true, true}; }
  bool contains(double v) const;
  std::string describe() const;  ///< e.g. "a finite number > 0"
};

class TomlTable {
 public:
  TomlTable(const toml::table& table, std::string path, std::shared_ptr<const std::string> file);

  bool has(std::string_view key) const;
  /// A required number when fallback is empty.
  double number(std::string_view key, std::optional<double> fallback, const NumberRange& range);
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback, std::int64_t low, std::int64_t high);
  std::string text(std::string_view key, std::optional<std::string> fallback,
                   const std::vector<std::string>& allowed = {});
  Vector3 vector3(std::string_view key, std::optional<Vector3> fallback);
  /// An array of exactly count numbers, each in range.
  std::vector<double> number_array(std::string_view key, std::size_t count, std::optional<std::vector<double>> fallback,
                                   const NumberRange& range);
  /// A vector that has no default: absent means "not given".
  std::optional<Vector3> optional_vector3(std::string_view key);
  std::optional<TomlTable> table(std::string_view key);
  std::vector<TomlTable> array_of_tables(std::string_view key);
  /// Mark a key as known without reading it (read elsewhere).
  void accept(std::string_view key);

  /// Throws for the first key that no reader asked for.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  [[noreturn]] void fail_value(std::string_view key, std::string_view expected) const;
  std::string key_path(std::string_view key) const;
  int line_of(std::string_view key) const;
  int line() const;

 private:
  const toml::node* lookup(std::string_view key);
  /// The message for a missing required key, pointing at a present key that looks like a misspelling of it.
  std::string missing(std::string_view key, std::string_view expected) const;
  std::string location(int line) const;

  const toml::table* table_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::set<std::string, std::less<>> known_;
};

/// The key among candidates closest to key (edit distance), or "" if none is close.
std::string nearest_key(std::string_view key, const std::vector<std::string>& candidates);

}  // namespace barsim
