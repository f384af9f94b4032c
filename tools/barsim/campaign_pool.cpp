// A campaign's chunks computed on threads.
#include "tools/barsim/campaign_pool.hpp"

#include <exception>
#include <mutex>
#include <thread>

#include "core/study/campaign_csv.hpp"

namespace barsim::cli {

bool compute_chunks(const Campaign& campaign, const std::vector<SampleRange>& chunks, int jobs,
                    const ChunkDone& finished, const std::function<bool()>& stop, std::atomic<std::int64_t>& done) {
  const std::string header = campaign_csv_header(campaign.spec().keys());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopped{false};
  std::mutex mutex;  // finished() and the first error
  std::exception_ptr error;
  const auto work = [&] {
    try {
      for (std::size_t c = next++; c < chunks.size() && !stopped; c = next++) {
        std::string text = header;
        for (std::int64_t k = chunks[c].begin; k < chunks[c].end; ++k) {
          if (stop && stop()) stopped = true;
          if (stopped) return;
          append_campaign_row(text, campaign.row(k));
          ++done;
        }
        const std::lock_guard lock(mutex);
        finished(c, chunks[c], text);
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      stopped = true;
    }
  };
  std::vector<std::thread> threads;
  const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), chunks.size());
  for (std::size_t t = 0; t < count; ++t) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return !stopped;
}

std::vector<SampleRange> split_range(const SampleRange& range, std::int64_t size) {
  std::vector<SampleRange> out;
  for (std::int64_t a = range.begin; a < range.end; a += size) out.push_back({a, std::min(range.end, a + size)});
  return out;
}

}  // namespace barsim::cli
