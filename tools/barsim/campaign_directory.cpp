// A campaign directory's files: preparing it, its parts, and merging them.
#include "tools/barsim/campaign_directory.hpp"

#include <fmt/format.h>

#include <fstream>
#include <regex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/run/file_text.hpp"
#include "core/study/campaign_csv.hpp"
#include "core/study/campaign_summary.hpp"
#include "runtime/process/main_support.hpp"

namespace barsim::cli {
namespace {

std::filesystem::path parts_of(const std::filesystem::path& directory) { return directory / "parts"; }

bool has_parts(const std::filesystem::path& directory) {
  std::error_code error;
  return std::filesystem::is_directory(parts_of(directory), error) &&
         !std::filesystem::is_empty(parts_of(directory), error);
}

/// With --resume, DIR must hold the campaign being given.
void check_same_campaign(const std::filesystem::path& file, const std::filesystem::path& directory,
                         const std::string& campaign_text, const std::string& scenario_text) {
  std::error_code error;
  for (const auto& [name, text] : {std::pair{"campaign.toml", &campaign_text}, {"scenario.toml", &scenario_text}}) {
    if (!std::filesystem::is_regular_file(directory / name, error) || file_text(directory / name) != *text) {
      throw dds::UsageError(fmt::format(
          "--resume: {} does not hold the campaign of {} ({} differs); give the campaign file it was started from, "
          "or another --out",
          directory.string(), file.string(), (directory / name).string()));
    }
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", temporary.string()));
  }
  std::filesystem::rename(temporary, path);
}

void prepare_campaign_directory(const std::filesystem::path& file, const std::filesystem::path& directory,
                                bool resume) {
  const CampaignSpec spec = read_campaign_file(file);
  std::string scenario_text;
  try {
    scenario_text = file_text(spec.scenario);
  } catch (const std::runtime_error&) {
    throw CampaignError(
        fmt::format("{}:{}: scenario {}: cannot read the file", spec.file, spec.scenario_line, spec.scenario.string()));
  }
  (void)Campaign(spec, scenario_text);  // every check, before anything is written
  const std::string campaign_text = relocated_campaign_text(spec, kCampaignScenarioName);
  if (has_parts(directory)) {
    if (!resume) {
      throw dds::UsageError(fmt::format(
          "{} holds finished parts of a campaign already; pass --resume to continue it, or give another --out",
          parts_of(directory).string()));
    }
    check_same_campaign(file, directory, campaign_text, scenario_text);
  }
  std::filesystem::create_directories(parts_of(directory));
  write_file_atomically(directory / "campaign.toml", campaign_text);
  write_file_atomically(directory / kCampaignScenarioName, scenario_text);
}

Campaign open_campaign(const std::filesystem::path& directory) {
  const std::filesystem::path file = directory / "campaign.toml";
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw CampaignError(
        fmt::format("{}: no campaign.toml: not a campaign directory (made by barsim campaign FILE "
                    "--out DIR)",
                    directory.string()));
  }
  CampaignSpec spec = read_campaign_file(file);
  return Campaign(std::move(spec), file_text(directory / kCampaignScenarioName));
}

std::filesystem::path part_path(const std::filesystem::path& directory, const SampleRange& range) {
  return parts_of(directory) / fmt::format("{:09d}-{:09d}.csv", range.begin, range.end);
}

std::vector<SampleRange> finished_parts(const std::filesystem::path& directory) {
  static const std::regex kName(R"(([0-9]{9})-([0-9]{9})\.csv)");
  std::vector<SampleRange> out;
  std::error_code error;
  if (!std::filesystem::is_directory(parts_of(directory), error)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(parts_of(directory))) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, kName)) out.push_back({std::stoll(m[1]), std::stoll(m[2])});
  }
  std::sort(out.begin(), out.end(), [](const SampleRange& a, const SampleRange& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  return out;
}

std::vector<SampleRange> missing_chunks(const std::vector<SampleRange>& parts, std::int64_t samples,
                                        std::int64_t chunk) {
  std::vector<SampleRange> out;
  std::int64_t next = 0;
  const auto add_gap = [&](std::int64_t end) {
    for (std::int64_t a = next; a < end; a += chunk) out.push_back({a, std::min(end, a + chunk)});
  };
  for (const SampleRange& p : parts) {
    if (p.begin > next) add_gap(std::min(p.begin, samples));
    next = std::max(next, p.end);
  }
  if (next < samples) add_gap(samples);
  return out;
}

void write_part(const std::filesystem::path& directory, const SampleRange& range, const std::string& text) {
  std::filesystem::create_directories(parts_of(directory));
  write_file_atomically(part_path(directory, range), text);
}

std::vector<CampaignRow> merge_parts(const std::filesystem::path& directory, const Campaign& campaign) {
  const std::int64_t samples = campaign.spec().samples;
  const std::vector<std::string> keys = campaign.spec().keys();
  const std::string header = campaign_csv_header(keys);
  std::vector<std::string> problems;
  std::int64_t next = 0;
  for (const SampleRange& p : finished_parts(directory)) {
    if (p.begin > next) problems.push_back(fmt::format("samples {} to {} are missing", next, p.begin - 1));
    if (p.begin < next)
      problems.push_back(fmt::format("{} overlaps the parts before it", part_path(directory, p).string()));
    if (p.end > samples || p.end <= p.begin) {
      problems.push_back(
          fmt::format("{} is not a part of samples 0 to {}", part_path(directory, p).string(), samples - 1));
    }
    next = std::max(next, p.end);
  }
  if (next < samples) problems.push_back(fmt::format("samples {} to {} are missing", next, samples - 1));
  if (!problems.empty()) {
    std::string all;
    for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
    throw std::runtime_error(fmt::format("{}: the parts do not cover the campaign's {} samples exactly once: {}",
                                         parts_of(directory).string(), samples, all));
  }
  std::string csv = header;
  std::vector<CampaignRow> rows;
  for (const SampleRange& p : finished_parts(directory)) {
    const std::filesystem::path path = part_path(directory, p);
    const std::string text = file_text(path);
    std::vector<CampaignRow> part = parse_campaign_csv(text, keys, path.string());
    for (std::int64_t k = 0; k < p.size(); ++k) {
      if (static_cast<std::int64_t>(part.size()) != p.size() ||
          part[static_cast<std::size_t>(k)].sample != p.begin + k) {
        throw std::runtime_error(
            fmt::format("{}: expected the rows of samples {} to {} in order", path.string(), p.begin, p.end - 1));
      }
    }
    csv.append(text, header.size());
    rows.insert(rows.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  write_file_atomically(directory / "campaign.csv", csv);
  write_file_atomically(directory / "summary.json", summarize_campaign(keys, rows).dump(2) + "\n");
  return rows;
}

}  // namespace barsim::cli
