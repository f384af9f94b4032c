// A campaign file (TOML, docs/campaigns.md): the scenario it varies, how many
// samples, the seed, one [[vary]] table per scenario key with its
// distribution, and the [criteria] a sample must meet. Read and checked
// here on its own; the checks that need the scenario (a key it does not
// have, a value it refuses) are campaign_sample.hpp's. No equation.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/scenario/toml_reader.hpp"

namespace barsim {

/// A campaign file that cannot be used; what() names the file and line.
class CampaignError : public ScenarioError {
 public:
  using ScenarioError::ScenarioError;
};

enum class Distribution {
  kUniform,         ///< low + (high - low) u
  kNormal,          ///< mean + std z
  kRelativeNormal,  ///< the scenario's own value (1 + std z)
  kChoice,          ///< one of values, uniformly at random
  kList,            ///< values[K % n], no draw
};

/// "uniform", "normal", "relative_normal", "choice", "list".
const char* distribution_name(Distribution d);

/// One [[vary]] table.
struct VarySpec {
  std::string key;  ///< the scenario key as written (also its campaign.csv column)
  Distribution distribution = Distribution::kUniform;
  double low = 0.0, high = 0.0;  ///< uniform
  double mean = 0.0;             ///< normal
  double std = 0.0;              ///< normal: absolute; relative_normal: a fraction of own_value
  toml::array values;            ///< choice, list: any TOML values
  double own_value = 0.0;        ///< relative_normal: the scenario's own value (set by Campaign)
  int index = 0;                 ///< counted from 1, in the file's order
  int line = 0;                  ///< of its [[vary]] header
};

struct CampaignCriteria {
  bool converged = false;                ///< the summary's converged is required
  std::optional<double> min_tension;     ///< [N] smallest tension of either cable >= this
  std::optional<double> max_tilt_deg;    ///< [deg] largest thrust angle from the vertical <= this
  std::optional<double> settled_within;  ///< [s] every judged setpoint phase settled within this
};

struct CampaignSpec {
  std::string file;                ///< as messages name it
  std::string text;                ///< the file's text
  std::filesystem::path scenario;  ///< the base scenario, resolved against the file's folder
  int scenario_line = 0;           ///< of `scenario = ...`
  std::int64_t samples = 0;
  std::uint64_t seed = 0;
  /// Each sample's trajectory_sha256 (default): false leaves the column
  /// empty and skips the trajectory's text, most of a sample's time.
  bool digest = true;
  std::vector<VarySpec> vary;
  CampaignCriteria criteria;

  /// The keys of the [[vary]] tables, in order.
  std::vector<std::string> keys() const;
  /// "FILE:LINE: [[vary]] I (KEY)", how messages about a [[vary]] begin.
  std::string where(const VarySpec& v) const;
};

/// Reads a campaign file's text; `file` names it in messages and the scenario
/// is found relative to `folder`. Throws CampaignError.
CampaignSpec parse_campaign(std::string_view text, const std::string& file, const std::filesystem::path& folder);
/// Reads a campaign file; throws CampaignError (also when it cannot be read).
CampaignSpec read_campaign_file(const std::filesystem::path& path);

/// The file's text with its scenario line replaced by `scenario = "NAME"`
/// (a campaign directory's campaign.toml, whose scenario sits beside it).
std::string relocated_campaign_text(const CampaignSpec& spec, const std::string& name);

}  // namespace barsim
