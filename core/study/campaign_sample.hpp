// One campaign checked against its scenario, and its samples: sample K's
// scenario (the base file's tables with K's drawn values and its own
// [scenario] seed), that scenario's text, and its run in-process
// (ClosedLoopSimulation, as `barsim sim` flies it) judged by the [criteria],
// with the SHA-256 of the trajectory.csv `barsim sim` would write for it
// (docs/campaigns.md). No equation.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/scenario/scenario_variation.hpp"
#include "core/study/campaign_draw.hpp"
#include "core/study/campaign_row.hpp"
#include "core/study/campaign_spec.hpp"

namespace barsim {

/// What campaign messages and every sample's scenario call the base scenario.
inline constexpr const char* kCampaignScenarioName = "scenario.toml";

class Campaign {
 public:
  /// The spec and the base scenario's text. Throws CampaignError naming the
  /// [[vary]] line for a key the scenario cannot take, a relative_normal on
  /// a key the scenario does not set, or a representative value (normal:
  /// mean; uniform: low and high; choice, list: each value) that the
  /// scenario refuses; ScenarioError for the scenario's own errors.
  Campaign(CampaignSpec spec, std::string_view scenario_text);

  const CampaignSpec& spec() const { return spec_; }

  SampleDraw draw(std::int64_t k) const { return draw_sample(spec_, k); }
  /// Sample k's scenario tables: its values set, [scenario] seed its own.
  toml::table sample_table(const SampleDraw& draw) const;
  /// Sample k's scenario file: it reads back to the very same scenario.
  std::string sample_text(std::int64_t k) const;
  /// Sample k run and judged; a scenario its reader refuses is a `refused` row.
  CampaignRow row(std::int64_t k) const;

 private:
  /// Throws CampaignError when the scenario refuses value for v.
  void check_value(const VarySpec& v, const toml::node& value) const;

  CampaignSpec spec_;
  ScenarioVariation base_;
};

/// The run of one scenario: its outcome, metrics and trajectory digest.
struct SampleRun {
  SampleOutcome outcome = SampleOutcome::kCompleted;
  std::string reason;
  SampleMetrics metrics;
  std::string trajectory_sha256;
};
/// Flies the scenario in-process to its end or a physics fault; with
/// `digest`, hashes the trajectory.csv barsim sim would write for it.
SampleRun run_sample(const Scenario& scenario, bool digest = true);

/// Whether a run meets every criterion (a stopped or refused one never does).
bool meets(const CampaignCriteria& criteria, SampleOutcome outcome, const SampleMetrics& metrics);

}  // namespace barsim
