// The campaign subcommands that work on a campaign directory's samples:
// scenario (a sample's scenario file), replay (a sample flown as barsim sim
// flies it), run (one part, the Dask and Slurm tasks' protocol) and slurm
// (a job array of run tasks). docs/campaigns.md.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <regex>

#include "core/run/file_text.hpp"
#include "core/study/campaign_csv.hpp"
#include "core/study/sha256.hpp"
#include "runtime/process/signals.hpp"
#include "tools/barsim/campaign_directory.hpp"
#include "tools/barsim/campaign_pool.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

void check_sample(const Campaign& c, std::int64_t k) {
  if (k < 0 || k >= c.spec().samples) {
    throw dds::UsageError(fmt::format("sample {}: expected K from 0 to {}", k, c.spec().samples - 1));
  }
}

/// --samples A:B or --chunk I/N as a range of [0, samples).
SampleRange range_of(const CampaignRunOptions& o, std::int64_t samples) {
  std::smatch m;
  if (o.samples.empty() == o.chunk.empty())
    throw dds::UsageError("barsim campaign run: give --samples A:B or --chunk I/N");
  if (!o.samples.empty()) {
    if (!std::regex_match(o.samples, m, std::regex(R"(([0-9]{1,12}):([0-9]{1,12}))")) ||
        std::stoll(m[1]) >= std::stoll(m[2]) || std::stoll(m[2]) > samples) {
      throw dds::UsageError(
          fmt::format("--samples {}: expected A:B with 0 <= A < B <= {} (the campaign's samples)", o.samples, samples));
    }
    return {std::stoll(m[1]), std::stoll(m[2])};
  }
  if (!std::regex_match(o.chunk, m, std::regex(R"(([0-9]{1,9})/([0-9]{1,9}))")) || std::stoll(m[1]) < 1 ||
      std::stoll(m[1]) > std::stoll(m[2])) {
    throw dds::UsageError(fmt::format("--chunk {}: expected I/N with 1 <= I <= N", o.chunk));
  }
  const std::int64_t i = std::stoll(m[1]), n = std::stoll(m[2]);
  return {samples * (i - 1) / n, samples * i / n};
}

/// The digest campaign.csv or a part records for sample k, if any does.
std::optional<std::string> recorded_digest(const std::filesystem::path& directory, const Campaign& c, std::int64_t k) {
  std::vector<std::filesystem::path> files;
  for (const SampleRange& p : finished_parts(directory))
    if (p.begin <= k && k < p.end) files.push_back(part_path(directory, p));
  files.push_back(directory / "campaign.csv");
  std::error_code error;
  for (const std::filesystem::path& f : files) {
    if (!std::filesystem::is_regular_file(f, error)) continue;
    for (const CampaignRow& r : parse_campaign_csv(file_text(f), c.spec().keys(), f.string()))
      if (r.sample == k) return r.trajectory_sha256;
  }
  return std::nullopt;
}

/// A path as a single-quoted shell word.
std::string shell_word(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

int campaign_scenario(const CampaignSampleOptions& o) {
  const Campaign c = open_campaign(o.directory);
  check_sample(c, o.sample);
  fmt::print("{}", c.sample_text(o.sample));
  return kExitOk;
}

int campaign_replay(const CampaignSampleOptions& o) {
  const Campaign c = open_campaign(o.directory);
  check_sample(c, o.sample);
  std::filesystem::create_directories(o.out);
  const std::filesystem::path scenario = o.out / kCampaignScenarioName;
  write_file_atomically(scenario, c.sample_text(o.sample));
  SimOptions sim_options{scenario, o.out, std::nullopt, std::nullopt, true, o.quiet, o.no_plots};
  const int status = sim(sim_options);  // a campaign's samples are flown whatever their analysis says
  const std::optional<std::string> recorded = recorded_digest(o.directory, c, o.sample);
  if (!recorded || recorded->empty()) {
    if (!o.quiet) {
      fmt::print(stderr, "barsim campaign replay: sample {} has no recorded digest to check ({})\n", o.sample,
                 c.spec().digest ? "its part is not in DIR/parts yet" : "the campaign has digest = false");
    }
    return status;
  }
  Sha256 digest;
  digest.update(file_text(o.out / "trajectory.csv"));
  if (digest.hex() != *recorded) {
    fmt::print(stderr, "barsim campaign replay: {}/trajectory.csv does not hash to sample {}'s recorded {}\n",
               o.out.string(), o.sample, *recorded);
    return kExitFailure;
  }
  if (!o.quiet) fmt::print(stderr, "barsim campaign replay: trajectory.csv hashes to the recorded {}\n", *recorded);
  return status;
}

int campaign_run(const CampaignRunOptions& o) {
  const dds::ShutdownSignals signals;
  const Campaign c = open_campaign(o.directory);
  const SampleRange range = range_of(o, c.spec().samples);
  const int jobs = std::max(1, o.jobs);
  const std::vector<SampleRange> pieces = split_range(range, std::max<std::int64_t>(1, range.size() / (4 * jobs)));
  std::vector<std::string> texts(pieces.size());
  std::atomic<std::int64_t> done{0};
  const bool completed = compute_chunks(
      c, pieces, jobs, [&](std::size_t index, const SampleRange&, const std::string& text) { texts[index] = text; },
      [&] { return signals.received() != 0; }, done);
  if (!completed || signals.received() != 0) return kExitInterrupted;
  const std::string header = campaign_csv_header(c.spec().keys());
  std::string out = header;
  for (const std::string& t : texts) out.append(t, header.size());
  if (!o.to_stdout) {
    write_part(o.directory, range, out);
    return kExitOk;
  }
  if (std::fwrite(out.data(), 1, out.size(), stdout) != out.size() || std::fflush(stdout) != 0) {
    throw std::runtime_error("cannot write the rows to standard output");
  }
  return kExitOk;
}

int campaign_slurm(const CampaignSlurmOptions& o) {
  if (!o.from.empty()) prepare_campaign_directory(o.from, o.directory, false);
  const Campaign c = open_campaign(o.directory);
  const std::int64_t samples = c.spec().samples;
  const std::int64_t tasks =
      o.tasks > 0 ? std::min<std::int64_t>(o.tasks, samples) : std::max<std::int64_t>(1, (samples + 99) / 100);
  const std::string program = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string directory = std::filesystem::absolute(o.directory).lexically_normal().string();
  const std::string barsim = shell_word(program), dir = shell_word(directory);
  std::filesystem::create_directories(o.directory / "slurm");
  const std::string script = fmt::format(
      "#!/bin/bash\n"
      "# barsim campaign slurm: {0} array tasks, task I computing the I-th of {0} equal ranges of the {1} samples\n"
      "# into {2}/parts. Submit it with: sbatch {2}/slurm.sh\n"
      "#SBATCH --job-name=barsim-campaign\n"
      "#SBATCH --array=1-{0}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --output={2}/slurm/task-%a.out\n"
      "exec {3} campaign run {4} --chunk \"$SLURM_ARRAY_TASK_ID/{0}\"\n"
      "# When every task has finished: {3} campaign merge {4}\n",
      tasks, samples, directory, barsim, dir);
  write_file_atomically(o.directory / "slurm.sh", script);
  std::filesystem::permissions(o.directory / "slurm.sh", std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add);
  fmt::print("barsim campaign slurm: wrote {}; sbatch it, then run {} campaign merge {}\n",
             (o.directory / "slurm.sh").string(), barsim, dir);
  return kExitOk;
}

}  // namespace barsim::cli
