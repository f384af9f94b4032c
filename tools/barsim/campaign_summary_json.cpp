// summary.json's counts until core/study/campaign_summary.hpp is in: no equation.
#include "tools/barsim/campaign_summary_json.hpp"

namespace barsim::cli {

nlohmann::json campaign_summary_json(const std::vector<std::string>& keys, const std::vector<CampaignRow>& rows) {
  std::size_t succeeded = 0;
  for (const CampaignRow& r : rows) succeeded += r.success ? 1 : 0;
  return {{"keys", keys},
          {"samples", rows.size()},
          {"succeeded", succeeded},
          {"success_rate", rows.empty() ? 0.0 : static_cast<double>(succeeded) / static_cast<double>(rows.size())}};
}

}  // namespace barsim::cli
