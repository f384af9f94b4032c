// Scenarios that differ from one file by a few numbers named by key (the points
// of a stability map): no equation.

#include "core/scenario/scenario_variation.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <utility>

#include "core/scenario/scenario_reader.hpp"

namespace barsim {
namespace {

struct Segment {
  std::string name;
  std::optional<std::int64_t> id;  ///< name[N]: the entry whose id is N
};

std::vector<Segment> segments_of(const std::string& key) {
  std::vector<Segment> out;
  std::stringstream in(key);
  std::string part;
  while (std::getline(in, part, '.')) {
    if (!part.empty() && part.find_first_not_of("0123456789") == std::string::npos && !out.empty() && !out.back().id) {
      out.back().id = std::stoll(part);  // name.N: the same entry as name[N]
      continue;
    }
    Segment s;
    const auto open = part.find('[');
    s.name = part.substr(0, open);
    if (open != std::string::npos) {
      const auto close = part.find(']', open);
      try {
        if (close != part.size() - 1) throw std::invalid_argument("no closing bracket at the end");
        s.id = std::stoll(part.substr(open + 1, close - open - 1));
      } catch (const std::exception&) {
        throw ScenarioError(fmt::format("key {}: expected name[N] with N an id, got \"{}\"", key, part));
      }
    }
    if (s.name.empty()) throw ScenarioError(fmt::format("key {}: an empty name in the path", key));
    out.push_back(s);
  }
  if (out.empty()) throw ScenarioError("an empty key");
  if (out.back().id) throw ScenarioError(fmt::format("key {}: the last part names a number, not an entry", key));
  return out;
}

/// The table a segment names under `parent`; created when `create` and it is a plain table.
toml::table* step_into(toml::table& parent, const Segment& s, const std::string& key, bool create) {
  toml::node* node = parent.get(s.name);
  if (!s.id) {
    if (node == nullptr && create) node = &parent.insert_or_assign(s.name, toml::table{}).first->second;
    if (node == nullptr || !node->is_table()) {
      throw ScenarioError(fmt::format("key {}: the scenario has no table {}", key, s.name));
    }
    return node->as_table();
  }
  toml::array* entries = node == nullptr ? nullptr : node->as_array();
  if (entries != nullptr) {
    for (toml::node& entry : *entries) {
      toml::table* t = entry.as_table();
      if (t == nullptr) continue;
      const std::optional<std::int64_t> id = (*t)["id"].value<std::int64_t>();
      if (id && *id == *s.id) return t;
    }
  }
  throw ScenarioError(fmt::format("key {}: the scenario has no [[{}]] entry with id = {}", key, s.name, *s.id));
}

toml::table& table_of(toml::table& root, const std::vector<Segment>& path, const std::string& key, bool create) {
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) t = step_into(*t, path[k], key, create);
  return *t;
}

}  // namespace

ScenarioVariation::ScenarioVariation(const std::filesystem::path& path) : source_(path.string()) {
  (void)read_scenario(path);  // the file's own errors, with their lines
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  root_ = parse_scenario_toml(text.str(), source_);
}

ScenarioVariation::ScenarioVariation(std::string_view text, std::string source) : source_(std::move(source)) {
  (void)read_scenario_text(text, source_);  // the file's own errors, with their lines
  root_ = parse_scenario_toml(text, source_);
}

std::optional<double> ScenarioVariation::value(const std::string& key) const {
  const toml::node* node = value_node(key);
  if (node == nullptr) return std::nullopt;
  if (const auto v = node->value<double>()) return v;
  throw ScenarioError(fmt::format("key {}: the scenario's value is not a number", key));
}

const toml::node* ScenarioVariation::value_node(const std::string& key) const {
  const std::vector<Segment> path = segments_of(key);
  // step_into takes a mutable table; with create false it changes nothing.
  toml::table* t = const_cast<toml::table*>(&root_);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (!path[k].id && t->get(path[k].name) == nullptr) return nullptr;  // a table the file leaves out
    t = step_into(*t, path[k], key, false);
  }
  return t->get(path.back().name);
}

Scenario ScenarioVariation::with(const std::vector<KeyValue>& values) const {
  std::vector<KeyNode> nodes;
  std::vector<toml::value<double>> numbers;
  numbers.reserve(values.size());
  for (const auto& [key, value] : values) {
    numbers.emplace_back(value);
    nodes.emplace_back(key, &numbers.back());
  }
  return scenario_of(table_with(nodes));
}

toml::table ScenarioVariation::table_with(const std::vector<KeyNode>& values) const {
  toml::table root = root_;
  for (const auto& [key, value] : values) {
    const std::vector<Segment> path = segments_of(key);
    toml::table& parent = table_of(root, path, key, true);
    value->visit([&](const auto& v) { parent.insert_or_assign(path.back().name, v); });
  }
  return root;
}

Scenario ScenarioVariation::scenario_of(const toml::table& root) const {
  return compile_scenario(read_scenario_table(root, source_));
}

}  // namespace barsim
