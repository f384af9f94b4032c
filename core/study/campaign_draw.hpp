// What a campaign's sample K draws: a pure function of (seed, K), the
// counter-based stream RandomStream(seed, kCampaign) at step K, [[vary]] i
// from slot i, the sample's own [scenario] seed from slot 0xFFFF
// (docs/campaigns.md). No equation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/study/campaign_row.hpp"
#include "core/study/campaign_spec.hpp"

namespace barsim {

/// The slot of a sample's own scenario seed.
inline constexpr std::uint32_t kSampleSeedSlot = 0xFFFF;

struct SampleDraw {
  std::int64_t sample = 0;
  std::uint64_t seed = 0;  ///< its [scenario] seed: the slot's first word, in [0, kMaxSeed]
  toml::array values;      ///< one per [[vary]], in order
};

/// Sample k's values (k >= 0). A relative_normal uses the spec's own_value.
SampleDraw draw_sample(const CampaignSpec& spec, std::int64_t k);

/// One [[vary]]'s value as campaign.csv writes it: a number in fmt's
/// shortest form (a boolean as its TOML word, with number 1 or 0), anything
/// else as its TOML text.
VariedValue varied_value(const toml::node& value);

/// A value's TOML text (`"kalman"`, `[ 0.0, 1.0 ]`).
std::string toml_text(const toml::node& value);

}  // namespace barsim
