// campaign.csv and the part files it is merged from (docs/campaigns.md):
// `sample,seed,<one column per [[vary]] key>,outcome,reason,converged,
// min_tension,max_tilt_deg,settling_time,final_position_error,success,
// trajectory_sha256`; numbers in fmt's shortest round-trip form, booleans
// 1/0, an empty field for none, a field quoted only when it holds a comma, a
// quote or a line break. Read back for resuming and merging. No equation.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/study/campaign_row.hpp"

namespace barsim {

/// The header line, with its newline.
std::string campaign_csv_header(const std::vector<std::string>& keys);
/// Appends the row's line, with its newline.
void append_campaign_row(std::string& out, const CampaignRow& row);
/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

/// The rows of a campaign.csv or part file's text (header first, with these
/// keys). Throws CampaignError naming source and line for anything else.
std::vector<CampaignRow> parse_campaign_csv(std::string_view text, const std::vector<std::string>& keys,
                                            const std::string& source);

}  // namespace barsim
