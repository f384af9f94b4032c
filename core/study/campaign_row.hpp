// One sample of a campaign as DIR/campaign.csv holds it (docs/campaigns.md):
// what was drawn, how the run ended, the verdict metrics the criteria judge,
// and the digest of its trajectory. No equation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace barsim {

/// How a sample's run ended.
enum class SampleOutcome {
  kCompleted,  ///< the run reached its duration
  kStopped,    ///< a physics fault stopped it (reason: the fault's message)
  kRefused,    ///< its drawn scenario was refused by the reader (reason: why); nothing was run
};

/// "completed", "stopped", "refused".
const char* outcome_word(SampleOutcome outcome);

/// One [[vary]] key's value in a sample: its TOML text, and the number when it is one.
struct VariedValue {
  std::string text;              ///< as campaign.csv writes it: a number in shortest form, else TOML text
  std::optional<double> number;  ///< the value when it is a number (or a boolean, as 0/1)
};

/// The verdict metrics of one run (empty for a refused sample).
struct SampleMetrics {
  bool converged = false;     ///< summary.json's converged
  double min_tension = 0.0;   ///< [N] the smallest tension of either cable over the run
  double max_tilt_deg = 0.0;  ///< [deg] the largest angle of either vehicle's thrust from the vertical
  std::optional<double>
      settling_time;  ///< [s] the longest settling time of the judged setpoint phases; empty when one did not settle
  double final_position_error = 0.0;  ///< [m] |p - p*| at the end
};

struct CampaignRow {
  std::int64_t sample = 0;
  std::uint64_t seed = 0;           ///< the sample's [scenario] seed
  std::vector<VariedValue> values;  ///< one per [[vary]], in the file's order
  SampleOutcome outcome = SampleOutcome::kCompleted;
  std::string reason;                    ///< why it stopped or was refused; empty when completed
  std::optional<SampleMetrics> metrics;  ///< empty when refused
  bool success = false;                  ///< completed and every [criteria] met
  std::string trajectory_sha256;         ///< lowercase hex; empty when refused
};

}  // namespace barsim
