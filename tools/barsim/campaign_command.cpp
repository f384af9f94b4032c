// barsim campaign FILE --out DIR: prepares the campaign directory, computes
// the missing parts on this machine's threads (or has barsim-campaign-dask
// compute them on a Dask cluster), then merges them; and barsim campaign
// merge DIR (docs/campaigns.md).
#include <fmt/format.h>

#include <chrono>
#include <thread>

#include "runtime/process/signals.hpp"
#include "tools/barsim/campaign_directory.hpp"
#include "tools/barsim/campaign_pool.hpp"
#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"
#include "tools/barsim/progress_line.hpp"

namespace barsim::cli {
namespace {

/// Samples per part when not given: about four parts per thread, at most 50 samples each.
std::int64_t chunk_size(std::int64_t samples, int jobs) {
  return std::clamp<std::int64_t>((samples + 4 * jobs - 1) / (4 * jobs), 1, 50);
}

std::string progress_text(std::int64_t done, std::int64_t total, double seconds) {
  const auto filled = static_cast<std::size_t>(total > 0 ? 30 * done / total : 30);
  return fmt::format("barsim campaign: [{:<30}] {}/{} samples, {:.1f} samples/s", std::string(filled, '#'), done, total,
                     seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0);
}

/// The missing parts computed on jobs threads, with a progress line unless
/// quiet. False when a signal stopped it (the finished parts are kept).
bool compute_locally(const std::filesystem::path& directory, const Campaign& campaign, int jobs, std::int64_t chunk,
                     bool quiet) {
  const dds::ShutdownSignals signals;  // before the threads: they inherit the blocked signals
  const std::vector<SampleRange> chunks = missing_chunks(finished_parts(directory), campaign.spec().samples, chunk);
  std::int64_t total = 0;
  for (const SampleRange& c : chunks) total += c.size();
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> running{true};
  bool completed = true;
  const auto started = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      completed = compute_chunks(
          campaign, chunks, jobs,
          [&](std::size_t, const SampleRange& c, const std::string& text) { write_part(directory, c, text); },
          [&] { return signals.received() != 0; }, done);
    } catch (...) {
      error = std::current_exception();
    }
    running = false;
  });
  ProgressLine progress;
  while (running) {
    if (!quiet) progress.update(progress_text(done, total, seconds()));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  worker.join();
  if (!quiet) {
    progress.update(progress_text(done, total, seconds()));
    progress.finish();
  }
  if (error) std::rethrow_exception(error);
  return completed && signals.received() == 0;
}

/// barsim-campaign-dask DIR URL [--chunk-size S] [--resume]: its exit status.
int compute_on_dask(const CampaignOptions& o) {
  const std::filesystem::path program = sibling_program("barsim-campaign-dask");
  std::error_code error;
  if (!std::filesystem::exists(program, error)) {
    throw std::runtime_error(fmt::format("--dask needs {}, which is not installed next to barsim", program.string()));
  }
  std::vector<std::string> argv{program.string(), o.out.string(), o.dask};
  if (o.chunk_size > 0) {
    argv.push_back("--chunk-size");
    argv.push_back(std::to_string(o.chunk_size));
  }
  if (o.resume) argv.push_back("--resume");
  // A terminal's Ctrl-C reaches the driver itself (one process group), and
  // a signal sent to this process alone is passed on: either way this
  // process waits for the driver to keep its parts, and ends as it did.
  dds::ShutdownSignals signals;
  return run_program(argv, &signals);
}

/// The figures, by barsim-campaign-plot when it is installed.
int plot_campaign(const std::filesystem::path& directory, bool quiet) {
  const std::filesystem::path program = sibling_program("barsim-campaign-plot");
  std::error_code error;
  if (!std::filesystem::exists(program, error)) return kExitOk;
  std::vector<std::string> argv{program.string(), directory.string()};
  if (quiet) argv.push_back("--quiet");
  return run_program(argv) == 0 ? kExitOk : kExitFailure;
}

int merged(const std::filesystem::path& directory, const Campaign& campaign, bool quiet, bool no_plots) {
  const std::vector<CampaignRow> rows = merge_parts(directory, campaign);
  if (!quiet) {
    std::size_t succeeded = 0;
    for (const CampaignRow& r : rows) succeeded += r.success ? 1 : 0;
    fmt::print(stderr, "barsim campaign: {} of {} samples succeeded; wrote {}\n", succeeded, rows.size(),
               (directory / "campaign.csv").string());
  }
  return no_plots ? kExitOk : plot_campaign(directory, quiet);
}

}  // namespace

int campaign(const CampaignOptions& o) {
  if (o.file.empty())
    throw dds::UsageError("campaign: expected a campaign FILE or a subcommand (barsim campaign --help)");
  if (o.out.empty()) throw dds::UsageError("campaign FILE: --out DIR is required, the campaign directory to write");
  prepare_campaign_directory(o.file, o.out, o.resume);
  const Campaign c = open_campaign(o.out);
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!o.dask.empty()) {
    const int status = compute_on_dask(o);
    if (status != 0) {
      fmt::print(stderr, "barsim campaign: barsim-campaign-dask exited {}; the finished parts are in {}\n", status,
                 (o.out / "parts").string());
      return status == kExitInterrupted ? kExitInterrupted : kExitFailure;
    }
  } else if (!compute_locally(o.out, c, jobs, o.chunk_size > 0 ? o.chunk_size : chunk_size(c.spec().samples, jobs),
                              o.quiet)) {
    fmt::print(stderr,
               "barsim campaign: interrupted; the finished parts are in {}: barsim campaign {} --out {} --resume "
               "computes the rest\n",
               (o.out / "parts").string(), o.file.string(), o.out.string());
    return kExitInterrupted;
  }
  return merged(o.out, c, o.quiet, o.no_plots);
}

int campaign_merge(const CampaignMergeOptions& o) {
  return merged(o.directory, open_campaign(o.directory), o.quiet, o.no_plots);
}

}  // namespace barsim::cli
