// Reading a campaign file, every key checked with its line: no equation.

#include "core/study/campaign_spec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace barsim {
namespace {

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

/// Reads one table's keys, failing with the file and line of what is wrong.
class Keys {
 public:
  Keys(const toml::table& table, std::string file, std::string what)
      : table_(table), file_(std::move(file)), what_(std::move(what)) {}

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw CampaignError(fmt::format("{}:{}: {}{}", file_, line, what_, message));
  }
  [[noreturn]] void fail(std::string_view key, const std::string& message) const {
    const toml::node* node = table_.get(key);
    fail(node != nullptr ? line_of(*node) : line_of(table_), message);
  }
  const toml::node* get(std::string_view key) {
    known_.insert(std::string(key));
    return table_.get(key);
  }
  std::optional<double> number(std::string_view key) {
    const toml::node* node = get(key);
    if (node == nullptr) return std::nullopt;
    const std::optional<double> v = node->is_number() ? node->value<double>() : std::nullopt;
    if (!v || !std::isfinite(*v)) fail(key, fmt::format("{} must be a finite number, got {}", key, text_of(*node)));
    return v;
  }
  double required_number(std::string_view key, const std::string& needed_for) {
    const std::optional<double> v = number(key);
    if (!v) fail(line_of(table_), fmt::format("{} needs {}", needed_for, key));
    return *v;
  }
  std::optional<std::int64_t> integer(std::string_view key, std::int64_t low, std::int64_t high) {
    const toml::node* node = get(key);
    if (node == nullptr) return std::nullopt;
    const std::optional<std::int64_t> v = node->is_integer() ? node->value<std::int64_t>() : std::nullopt;
    if (!v || *v < low || *v > high) {
      fail(key, fmt::format("{} must be an integer from {} to {}, got {}", key, low, high, text_of(*node)));
    }
    return v;
  }
  std::optional<bool> boolean(std::string_view key) {
    const toml::node* node = get(key);
    if (node == nullptr) return std::nullopt;
    if (!node->is_boolean()) fail(key, fmt::format("{} must be true or false, got {}", key, text_of(*node)));
    return node->value<bool>();
  }
  std::optional<std::string> text(std::string_view key) {
    const toml::node* node = get(key);
    if (node == nullptr) return std::nullopt;
    if (!node->is_string()) fail(key, fmt::format("{} must be a string, got {}", key, text_of(*node)));
    return node->value<std::string>();
  }
  /// Fails for the first key nobody asked for, saying which were expected.
  void reject_unknown(const std::string& expected) const {
    for (const auto& [key, node] : table_) {
      if (!known_.contains(std::string(key.str()))) {
        fail(line_of(node), fmt::format("unknown key {} (expected {})", key.str(), expected));
      }
    }
  }
  static std::string text_of(const toml::node& node) {
    std::ostringstream out;
    node.visit([&](const auto& v) { out << toml::toml_formatter(v); });
    return out.str();
  }

 private:
  const toml::table& table_;
  std::string file_, what_;
  std::set<std::string> known_;
};

Distribution distribution_of(Keys& keys) {
  const std::optional<std::string> name = keys.text("distribution");
  if (!name) keys.fail("key", "no distribution (expected uniform, normal, relative_normal, choice or list)");
  for (Distribution d : {Distribution::kUniform, Distribution::kNormal, Distribution::kRelativeNormal,
                         Distribution::kChoice, Distribution::kList}) {
    if (*name == distribution_name(d)) return d;
  }
  keys.fail(
      "distribution",
      fmt::format("distribution {} is unknown (expected uniform, normal, relative_normal, choice or list)", *name));
}

VarySpec vary_of(const toml::table& table, const std::string& file, int index) {
  VarySpec v;
  v.index = index;
  v.line = line_of(table);
  Keys keys(table, file, fmt::format("[[vary]] {}: ", index));
  const std::optional<std::string> key = keys.text("key");
  if (!key || key->empty()) keys.fail(v.line, "no key (expected the scenario key to vary, e.g. world.bar.mass)");
  v.key = *key;
  Keys named(table, file, fmt::format("[[vary]] {} ({}): ", index, v.key));
  named.get("key");
  v.distribution = distribution_of(named);
  switch (v.distribution) {
    case Distribution::kUniform:
      v.low = named.required_number("low", "uniform");
      v.high = named.required_number("high", "uniform");
      if (v.low > v.high) named.fail("low", fmt::format("low must be <= high, got low {} > high {}", v.low, v.high));
      named.reject_unknown("key, distribution, low, high");
      break;
    case Distribution::kNormal:
      v.mean = named.required_number("mean", "normal");
      [[fallthrough]];
    case Distribution::kRelativeNormal:
      v.std = named.required_number("std", distribution_name(v.distribution));
      if (v.std < 0.0) named.fail("std", fmt::format("std must be >= 0, got {}", v.std));
      named.reject_unknown(v.distribution == Distribution::kNormal ? "key, distribution, mean, std"
                                                                   : "key, distribution, std");
      break;
    case Distribution::kChoice:
    case Distribution::kList: {
      const toml::node* values = named.get("values");
      if (values == nullptr || !values->is_array()) {
        named.fail(v.line, fmt::format("{} needs values, an array", distribution_name(v.distribution)));
      }
      v.values = *values->as_array();
      if (v.values.empty()) named.fail("values", "values must not be empty");
      named.reject_unknown("key, distribution, values");
      break;
    }
  }
  return v;
}

CampaignCriteria criteria_of(const toml::table& table, const std::string& file) {
  Keys keys(table, file, "[criteria]: ");
  CampaignCriteria c;
  c.converged = keys.boolean("converged").value_or(false);
  c.min_tension = keys.number("min_tension");
  c.max_tilt_deg = keys.number("max_tilt_deg");
  c.settled_within = keys.number("settled_within");
  if (c.settled_within && *c.settled_within < 0.0) keys.fail("settled_within", "settled_within must be >= 0");
  keys.reject_unknown("converged, min_tension, max_tilt_deg, settled_within");
  return c;
}

}  // namespace

const char* distribution_name(Distribution d) {
  switch (d) {
    case Distribution::kUniform:
      return "uniform";
    case Distribution::kNormal:
      return "normal";
    case Distribution::kRelativeNormal:
      return "relative_normal";
    case Distribution::kChoice:
      return "choice";
    case Distribution::kList:
      return "list";
  }
  return "?";
}

std::vector<std::string> CampaignSpec::keys() const {
  std::vector<std::string> out;
  for (const VarySpec& v : vary) out.push_back(v.key);
  return out;
}

std::string CampaignSpec::where(const VarySpec& v) const {
  return fmt::format("{}:{}: [[vary]] {} ({})", file, v.line, v.index, v.key);
}

CampaignSpec parse_campaign(std::string_view text, const std::string& file, const std::filesystem::path& folder) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw CampaignError(fmt::format("{}:{}:{}: TOML syntax error: {}", file, e.source().begin.line,
                                    e.source().begin.column, e.description()));
  }
  CampaignSpec spec;
  spec.file = file;
  spec.text = std::string(text);
  Keys keys(root, file, "");
  const std::optional<std::string> scenario = keys.text("scenario");
  if (!scenario) keys.fail(1, "no scenario (expected scenario = \"FILE.toml\", relative to the campaign file)");
  spec.scenario = folder / *scenario;
  spec.scenario_line = line_of(*root.get("scenario"));
  const std::optional<std::int64_t> samples = keys.integer("samples", 1, std::int64_t{1'000'000'000});
  if (!samples) keys.fail(1, "no samples (expected samples = N, how many samples to run)");
  spec.samples = *samples;
  spec.seed = static_cast<std::uint64_t>(keys.integer("seed", 0, std::numeric_limits<std::int64_t>::max()).value_or(0));
  spec.digest = keys.boolean("digest").value_or(true);
  if (const toml::node* vary = keys.get("vary")) {
    const toml::array* tables = vary->as_array();
    if (tables == nullptr || !tables->is_array_of_tables()) keys.fail("vary", "vary must be [[vary]] tables");
    for (const toml::node& t : *tables)
      spec.vary.push_back(vary_of(*t.as_table(), file, static_cast<int>(spec.vary.size()) + 1));
  }
  if (const toml::node* criteria = keys.get("criteria")) {
    if (!criteria->is_table()) keys.fail("criteria", "criteria must be a [criteria] table");
    spec.criteria = criteria_of(*criteria->as_table(), file);
  }
  keys.reject_unknown("scenario, samples, seed, digest, [[vary]], [criteria]");
  return spec;
}

CampaignSpec read_campaign_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw CampaignError(fmt::format("{}: cannot open the campaign file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_campaign(text.str(), path.string(), path.parent_path());
}

std::string relocated_campaign_text(const CampaignSpec& spec, const std::string& name) {
  std::istringstream in(spec.text);
  std::string out, line;
  for (int n = 1; std::getline(in, line); ++n) {
    out += n == spec.scenario_line ? fmt::format("scenario = \"{}\"", name) : line;
    if (!in.eof()) out += '\n';
  }
  return out;
}

}  // namespace barsim
