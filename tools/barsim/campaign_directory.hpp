// A campaign directory (docs/campaigns.md): campaign.toml and scenario.toml
// (the campaign as given, its scenario beside it), parts/A-B.csv (finished
// rows of samples [A, B)), and once merged campaign.csv, summary.json and
// the figures. Self-contained: every command reads the campaign from it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/study/campaign_row.hpp"
#include "core/study/campaign_sample.hpp"

namespace barsim::cli {

/// Samples [begin, end).
struct SampleRange {
  std::int64_t begin = 0, end = 0;
  std::int64_t size() const { return end - begin; }
};

/// Writes DIR/campaign.toml and DIR/scenario.toml from a campaign file
/// (checked first: CampaignError). An existing DIR/parts with parts is
/// refused unless resume; with resume, DIR must hold this very campaign
/// (dds::UsageError otherwise).
void prepare_campaign_directory(const std::filesystem::path& file, const std::filesystem::path& directory, bool resume);

/// The campaign of a directory; throws CampaignError.
Campaign open_campaign(const std::filesystem::path& directory);

/// DIR/parts/A-B.csv, A and B zero-padded to 9 digits.
std::filesystem::path part_path(const std::filesystem::path& directory, const SampleRange& range);
/// The ranges of the parts present, sorted by their first sample.
std::vector<SampleRange> finished_parts(const std::filesystem::path& directory);
/// The samples of [0, samples) no part covers, as ranges of at most chunk samples.
std::vector<SampleRange> missing_chunks(const std::vector<SampleRange>& parts, std::int64_t samples,
                                        std::int64_t chunk);
/// Writes a part atomically (a .tmp file renamed).
void write_part(const std::filesystem::path& directory, const SampleRange& range, const std::string& text);

/// Writes a file atomically (a .tmp file renamed); throws std::runtime_error.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Checks the parts cover [0, samples) exactly once (else std::runtime_error
/// naming what is missing or doubled), writes campaign.csv and summary.json,
/// and returns the rows.
std::vector<CampaignRow> merge_parts(const std::filesystem::path& directory, const Campaign& campaign);

}  // namespace barsim::cli
