// A campaign's summary.json: counts, the success rate with its Wilson score
// interval (E. B. Wilson, "Probable inference, the law of succession, and
// statistical inference", J. Am. Stat. Assoc. 22 (1927) 209-212), the worst
// samples and each varied key's sensitivity. No equation of the paper or the
// companion.
#include "core/study/campaign_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace barsim {
namespace {

using nlohmann::json;

/// A rate as summary.json writes it: null when there is nothing to divide.
json rate(long successes, long trials) {
  return trials == 0 ? json(nullptr) : json(static_cast<double>(successes) / static_cast<double>(trials));
}

json interval_json(long successes, long trials) {
  const ProportionInterval w = wilson_interval(successes, trials);
  return {{"low", w.low}, {"high", w.high}};
}

/// {samples, succeeded, success_rate, wilson_95} of the rows `members`.
json tally(const std::vector<CampaignRow>& rows, const std::vector<std::size_t>& members) {
  const long n = static_cast<long>(members.size());
  const long k =
      static_cast<long>(std::count_if(members.begin(), members.end(), [&](std::size_t i) { return rows[i].success; }));
  return {{"samples", n}, {"succeeded", k}, {"success_rate", rate(k, n)}, {"wilson_95", interval_json(k, n)}};
}

/// A varied value in JSON: the number when it is one, else its TOML text.
json value_json(const VariedValue& v) { return v.number ? json(*v.number) : json(v.text); }

/// A key is numeric when every sample's value of it is a finite number.
bool is_numeric(const std::vector<CampaignRow>& rows, std::size_t key) {
  return std::all_of(rows.begin(), rows.end(), [&](const CampaignRow& r) {
    return r.values[key].number.has_value() && std::isfinite(*r.values[key].number);
  });
}

/// The largest success rate of the groups less the smallest (0 with fewer than two groups).
double spread(const json& groups) {
  double lowest = 1.0, highest = 0.0;
  for (const json& g : groups) {
    lowest = std::min(lowest, g["success_rate"].get<double>());
    highest = std::max(highest, g["success_rate"].get<double>());
  }
  return groups.size() < 2 ? 0.0 : highest - lowest;
}

/// The samples in the order of their value of `key` (ties: sample order), split into quantile bins.
json numeric_sensitivity(const std::vector<CampaignRow>& rows, std::size_t key) {
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return *rows[a].values[key].number < *rows[b].values[key].number;
  });
  std::vector<double> sorted(order.size());
  std::transform(order.begin(), order.end(), sorted.begin(),
                 [&](std::size_t i) { return *rows[i].values[key].number; });
  json bins = json::array();
  for (const QuantileBin& b : quantile_bins(sorted)) {
    json bin = {{"low", sorted[b.first]}, {"high", sorted[b.last - 1]}};
    bin.update(tally(rows, std::vector<std::size_t>(order.begin() + b.first, order.begin() + b.last)));
    bins.push_back(std::move(bin));
  }
  return {{"kind", "numeric"}, {"bins", bins}};
}

/// The samples grouped by their value of `key` (its text), in the order the values first appear.
json categorical_sensitivity(const std::vector<CampaignRow>& rows, std::size_t key) {
  std::vector<std::string> texts;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string& text = rows[i].values[key].text;
    std::size_t group = static_cast<std::size_t>(std::find(texts.begin(), texts.end(), text) - texts.begin());
    if (group == texts.size()) {
      texts.push_back(text);
      members.emplace_back();
    }
    members[group].push_back(i);
  }
  json values = json::array();
  for (std::size_t v = 0; v < texts.size(); ++v) {
    json entry = {{"value", texts[v]}};
    entry.update(tally(rows, members[v]));
    values.push_back(std::move(entry));
  }
  return {{"kind", "categorical"}, {"values", values}};
}

json sensitivity(const std::vector<std::string>& keys, const std::vector<CampaignRow>& rows) {
  json out = json::array();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    json entry = {{"key", keys[k]}};
    entry.update(is_numeric(rows, k) ? numeric_sensitivity(rows, k) : categorical_sensitivity(rows, k));
    entry["spread"] = spread(entry["kind"] == "numeric" ? entry["bins"] : entry["values"]);
    out.push_back(std::move(entry));
  }
  return out;
}

/// The keys by spread, largest first; equal spreads in the file's order.
json most_influential(const json& sensitivities) {
  std::vector<std::size_t> order(sensitivities.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sensitivities[a]["spread"].get<double>() > sensitivities[b]["spread"].get<double>();
  });
  json keys = json::array();
  for (const std::size_t i : order) keys.push_back(sensitivities[i]["key"]);
  return keys;
}

json sample_json(const std::vector<std::string>& keys, const CampaignRow& row) {
  json values = json::object();
  for (std::size_t k = 0; k < keys.size(); ++k) values[keys[k]] = value_json(row.values[k]);
  json out = {{"sample", row.sample}, {"seed", row.seed},
              {"values", values},     {"outcome", outcome_word(row.outcome)},
              {"reason", row.reason}, {"success", row.success}};
  const std::optional<SampleMetrics>& m = row.metrics;
  out["converged"] = m ? json(m->converged) : json(nullptr);
  out["min_tension"] = m ? json(m->min_tension) : json(nullptr);
  out["max_tilt_deg"] = m ? json(m->max_tilt_deg) : json(nullptr);
  out["settling_time"] = m && m->settling_time ? json(*m->settling_time) : json(nullptr);
  out["final_position_error"] = m ? json(m->final_position_error) : json(nullptr);
  return out;
}

/// The worst samples: every failed one first (sample order), then the
/// successful ones with the smallest min_tension (the cables' margin from
/// going slack; ties in sample order), up to kWorstSamples in all.
json worst(const std::vector<std::string>& keys, const std::vector<CampaignRow>& rows) {
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const CampaignRow &x = rows[a], &y = rows[b];
    if (x.success != y.success) return !x.success;
    if (!x.success) return x.sample < y.sample;
    const double tx = x.metrics ? x.metrics->min_tension : 0.0, ty = y.metrics ? y.metrics->min_tension : 0.0;
    return tx != ty ? tx < ty : x.sample < y.sample;
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(kWorstSamples)));
  json out = json::array();
  for (const std::size_t i : order) out.push_back(sample_json(keys, rows[i]));
  return out;
}

}  // namespace

ProportionInterval wilson_interval(long successes, long trials, double z) {
  if (trials < 0 || successes < 0 || successes > trials) {
    throw std::invalid_argument(fmt::format(
        "wilson_interval: {} successes of {} trials: expected 0 <= successes <= trials", successes, trials));
  }
  if (trials == 0) return {0.0, 1.0};
  // Wilson's score interval: the p whose normal test at p accepts the
  // observed rate, (p_hat + z^2/2n -+ z sqrt(p_hat(1 - p_hat)/n + z^2/4n^2)) / (1 + z^2/n).
  const double n = static_cast<double>(trials), p = static_cast<double>(successes) / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  // At 0 and n successes one end is exactly 0 or 1; the formula gets there only up to rounding.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

std::vector<QuantileBin> quantile_bins(const std::vector<double>& sorted_values, int bins) {
  const std::size_t n = sorted_values.size();
  if (bins < 1) throw std::invalid_argument(fmt::format("quantile_bins: {} bins: expected at least 1", bins));
  const std::size_t count = std::min(n, static_cast<std::size_t>(bins));
  std::vector<std::size_t> bounds = {0};
  for (std::size_t i = 1; i < count; ++i) {
    std::size_t at = (i * n + count / 2) / count;  // the nearest whole position to i n / count
    if (sorted_values[at - 1] == sorted_values[at]) {
      std::size_t begin = at, end = at;
      while (begin > 0 && sorted_values[begin - 1] == sorted_values[at]) --begin;
      while (end < n && sorted_values[end] == sorted_values[at]) ++end;
      at = at - begin < end - at ? begin : end;
    }
    bounds.push_back(std::max(bounds.back(), at));
  }
  bounds.push_back(n);
  std::vector<QuantileBin> out;
  for (std::size_t i = 0; i + 1 < bounds.size(); ++i) {
    if (bounds[i] < bounds[i + 1]) out.push_back({bounds[i], bounds[i + 1]});
  }
  return out;
}

json summarize_campaign(const std::vector<std::string>& keys, const std::vector<CampaignRow>& rows) {
  for (const CampaignRow& r : rows) {
    if (r.values.size() != keys.size()) {
      throw std::invalid_argument(
          fmt::format("summarize_campaign: sample {} holds {} values: expected one per "
                      "[[vary]] key ({})",
                      r.sample, r.values.size(), keys.size()));
    }
  }
  const auto count = [&](auto predicate) {
    return static_cast<long>(std::count_if(rows.begin(), rows.end(), predicate));
  };
  const long n = static_cast<long>(rows.size());
  const long succeeded = count([](const CampaignRow& r) { return r.success; });
  const json sensitivities = sensitivity(keys, rows);
  return {{"samples", n},
          {"completed", count([](const CampaignRow& r) { return r.outcome == SampleOutcome::kCompleted; })},
          {"stopped", count([](const CampaignRow& r) { return r.outcome == SampleOutcome::kStopped; })},
          {"refused", count([](const CampaignRow& r) { return r.outcome == SampleOutcome::kRefused; })},
          {"succeeded", succeeded},
          {"success_rate", rate(succeeded, n)},
          {"wilson_95", interval_json(succeeded, n)},
          {"worst", worst(keys, rows)},
          {"sensitivity", sensitivities},
          {"most_influential", most_influential(sensitivities)}};
}

}  // namespace barsim
