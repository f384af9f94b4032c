// DIR/summary.json of a merged campaign: how many samples, how many
// succeeded, the success rate. (core/study/campaign_summary.hpp's
// summarize_campaign, with its interval, worst samples and sensitivities,
// takes this function's place once it is in.)
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/study/campaign_row.hpp"

namespace barsim::cli {

nlohmann::json campaign_summary_json(const std::vector<std::string>& keys, const std::vector<CampaignRow>& rows);

}  // namespace barsim::cli
