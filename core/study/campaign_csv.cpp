// Writing and reading campaign.csv: no equation.

#include "core/study/campaign_csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <iterator>

#include "core/study/campaign_spec.hpp"

namespace barsim {
namespace {

constexpr const char* kMetricColumns =
    "outcome,reason,converged,min_tension,max_tilt_deg,settling_time,final_position_error,success,trajectory_sha256";
constexpr std::size_t kFixedColumns = 11;  // sample, seed and the nine above

/// The CSV records of a text: fields split at commas outside quotes.
std::vector<std::vector<std::string>> records_of(std::string_view text, const std::string& source) {
  std::vector<std::vector<std::string>> out;
  std::vector<std::string> fields(1);
  bool quoted = false;
  int line = 1;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (quoted) {
      if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
        fields.back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        line += c == '\n' ? 1 : 0;
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      out.push_back(std::move(fields));
      fields.assign(1, std::string());
      ++line;
    } else {
      fields.back() += c;
    }
  }
  if (quoted) throw CampaignError(fmt::format("{}:{}: a quoted field does not end", source, line));
  if (fields.size() > 1 || !fields[0].empty()) {
    throw CampaignError(fmt::format("{}:{}: the last line does not end with a line break (cut short?)", source, line));
  }
  return out;
}

template <class T>
T number_of(const std::string& field, const std::string& where) {
  T value{};
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) {
    throw CampaignError(fmt::format("{}: expected a number, got \"{}\"", where, field));
  }
  return value;
}

bool flag_of(const std::string& field, const std::string& where) {
  if (field != "0" && field != "1") throw CampaignError(fmt::format("{}: expected 1 or 0, got \"{}\"", where, field));
  return field == "1";
}

SampleOutcome outcome_of(const std::string& field, const std::string& where) {
  for (SampleOutcome o : {SampleOutcome::kCompleted, SampleOutcome::kStopped, SampleOutcome::kRefused}) {
    if (field == outcome_word(o)) return o;
  }
  throw CampaignError(fmt::format("{}: expected completed, stopped or refused, got \"{}\"", where, field));
}

VariedValue value_of(const std::string& field) {
  if (field == "true" || field == "false") return VariedValue{field, field == "true" ? 1.0 : 0.0};
  double x = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), x);
  if (!field.empty() && error == std::errc() && end == field.data() + field.size()) return VariedValue{field, x};
  return VariedValue{field, std::nullopt};
}

CampaignRow row_of(const std::vector<std::string>& f, std::size_t keys, const std::string& where) {
  CampaignRow row;
  row.sample = number_of<std::int64_t>(f[0], where + " sample");
  row.seed = number_of<std::uint64_t>(f[1], where + " seed");
  for (std::size_t i = 0; i < keys; ++i) row.values.push_back(value_of(f[2 + i]));
  const std::size_t m = 2 + keys;
  row.outcome = outcome_of(f[m], where + " outcome");
  row.reason = f[m + 1];
  if (row.outcome != SampleOutcome::kRefused) {
    SampleMetrics metrics;
    metrics.converged = flag_of(f[m + 2], where + " converged");
    metrics.min_tension = number_of<double>(f[m + 3], where + " min_tension");
    metrics.max_tilt_deg = number_of<double>(f[m + 4], where + " max_tilt_deg");
    if (!f[m + 5].empty()) metrics.settling_time = number_of<double>(f[m + 5], where + " settling_time");
    metrics.final_position_error = number_of<double>(f[m + 6], where + " final_position_error");
    row.metrics = metrics;
  }
  row.success = flag_of(f[m + 7], where + " success");
  row.trajectory_sha256 = f[m + 8];
  return row;
}

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string campaign_csv_header(const std::vector<std::string>& keys) {
  std::string out = "sample,seed";
  for (const std::string& key : keys) {
    out += ',';
    out += csv_field(key);
  }
  out += ',';
  out += kMetricColumns;
  out += '\n';
  return out;
}

void append_campaign_row(std::string& out, const CampaignRow& row) {
  auto to = std::back_inserter(out);
  fmt::format_to(to, "{},{}", row.sample, row.seed);
  for (const VariedValue& v : row.values) fmt::format_to(to, ",{}", csv_field(v.text));
  fmt::format_to(to, ",{},{}", outcome_word(row.outcome), csv_field(row.reason));
  if (row.metrics) {
    const SampleMetrics& m = *row.metrics;
    fmt::format_to(to, ",{},{},{},", m.converged ? 1 : 0, m.min_tension, m.max_tilt_deg);
    if (m.settling_time) fmt::format_to(to, "{}", *m.settling_time);
    fmt::format_to(to, ",{}", m.final_position_error);
  } else {
    out += ",,,,,";
  }
  fmt::format_to(to, ",{},{}\n", row.success ? 1 : 0, row.trajectory_sha256);
}

std::vector<CampaignRow> parse_campaign_csv(std::string_view text, const std::vector<std::string>& keys,
                                            const std::string& source) {
  const std::string header = campaign_csv_header(keys);
  if (text.substr(0, header.size()) != header) {
    throw CampaignError(fmt::format("{}:1: expected the header {}", source, header.substr(0, header.size() - 1)));
  }
  std::vector<CampaignRow> rows;
  const std::vector<std::vector<std::string>> records = records_of(text.substr(header.size()), source);
  for (std::size_t k = 0; k < records.size(); ++k) {
    const std::string where = fmt::format("{}: row {}", source, k + 1);
    if (records[k].size() != kFixedColumns + keys.size()) {
      throw CampaignError(
          fmt::format("{}: expected {} fields, got {}", where, kFixedColumns + keys.size(), records[k].size()));
    }
    rows.push_back(row_of(records[k], keys.size(), where));
  }
  return rows;
}

}  // namespace barsim
