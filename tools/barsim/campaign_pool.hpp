// Computing a campaign's chunks on threads: each thread takes the next chunk
// not yet taken, computes its samples in order and hands over the chunk's
// text (campaign.csv's header and its rows). A stop request lets the samples
// in flight finish and drops their unfinished chunks.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/study/campaign_sample.hpp"
#include "tools/barsim/campaign_directory.hpp"

namespace barsim::cli {

/// Called, one at a time, with each finished chunk (and its index among the chunks) and its text.
using ChunkDone = std::function<void(std::size_t index, const SampleRange& chunk, const std::string& text)>;

/// Computes the chunks on `jobs` threads; `done` counts finished samples as
/// they come. Returns false when stop() said so before every chunk was done.
/// An exception of a thread is thrown again once all have ended.
bool compute_chunks(const Campaign& campaign, const std::vector<SampleRange>& chunks, int jobs,
                    const ChunkDone& finished, const std::function<bool()>& stop, std::atomic<std::int64_t>& done);

/// The chunks of a range, at most `size` samples each.
std::vector<SampleRange> split_range(const SampleRange& range, std::int64_t size);

}  // namespace barsim::cli
