// A run directory as one MCAP file (docs/tools.md): its trajectory as ROS 2
// messages (the poses of the bar and the vehicles, /tf, the 3D scene, and
// every column of trajectory.csv), its events and its processes' logs as
// rcl_interfaces/msg/Log, the scenario file and summary.json as metadata.
// No equation.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/mcap/mcap_writer.hpp"

namespace barsim::mcap {

struct ExportReport {
  std::filesystem::path file;
  std::size_t rows = 0;
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::string compression;            ///< of the chunks: "zstd", or "" (uncompressed)
  std::vector<std::string> warnings;  ///< e.g. a last row cut short, left out
};

/// Writes `out` from the run directory (trajectory.csv and scenario.toml
/// required; events.csv, summary.json and logs/ when there); `library`
/// names the writer in the file's header. Its chunks are compressed with
/// best_compression(). Throws std::runtime_error (or a
/// ScenarioError) naming the file and what was wrong.
ExportReport export_run(const std::filesystem::path& directory, const std::filesystem::path& out,
                        const std::string& library);

}  // namespace barsim::mcap
