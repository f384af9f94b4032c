// A campaign's summary.json (docs/campaigns.md, "summary.json"): how many
// samples succeeded, with the Wilson 95 % interval of the success rate, the
// worst samples, and which varied key the success depends on most. No
// equation of the paper or the companion.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/study/campaign_row.hpp"

namespace barsim {

/// The Wilson score interval of a proportion: `successes` of `trials`, at z.
struct ProportionInterval {
  double low = 0.0;
  double high = 1.0;
};

/// z of a two-sided 95 % normal interval, Phi^-1(0.975).
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson's interval for `successes` of `trials` (0 <= successes <= trials);
/// [0, 1] when trials is 0. Throws std::invalid_argument otherwise.
ProportionInterval wilson_interval(long successes, long trials, double z = kZ95);

/// How many bins the sensitivity of a numeric key splits the samples into.
inline constexpr int kSensitivityBins = 5;
/// How many samples summary.json's `worst` lists at most.
inline constexpr int kWorstSamples = 10;

/// One quantile bin of a numeric key: the samples [first, last) of the
/// order by (value, sample), with equal values never split across bins.
struct QuantileBin {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// Up to `bins` bins of about equal counts over the sorted `values`; a
/// boundary that would fall inside a run of equal values moves to the
/// nearer end of that run (the later one at equal distance), and bins left
/// empty are dropped. `sorted_values` must be in increasing order.
std::vector<QuantileBin> quantile_bins(const std::vector<double>& sorted_values, int bins = kSensitivityBins);

/// summary.json for the rows (in sample order) of a campaign whose [[vary]]
/// keys are `keys` (each row holds one value per key, in that order).
/// Throws std::invalid_argument when a row holds another number of values.
nlohmann::json summarize_campaign(const std::vector<std::string>& keys, const std::vector<CampaignRow>& rows);

}  // namespace barsim
