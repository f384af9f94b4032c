// barsim export: a run directory as an MCAP file (tools/mcap/run_export.hpp).
#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "runtime/process/version.hpp"
#include "tools/barsim/commands.hpp"
#include "tools/mcap/run_export.hpp"

namespace barsim::cli {
namespace {

std::filesystem::path mcap_file(const ExportOptions& o) { return o.out.empty() ? o.directory / "run.mcap" : o.out; }

void write_mcap(const ExportOptions& o, const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  const mcap::ExportReport report =
      mcap::export_run(o.directory, mcap_file(o), fmt::format("barsim {}", dds::kVersion));
  for (const std::string& w : report.warnings) fmt::print(stderr, "barsim {}: warning: {}\n", command, w);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    fmt::print("barsim {}: wrote {} ({} rows, {} messages in {} {} chunks, {:.1f} MB) in {:.3f} s\n", command,
               report.file.string(), report.rows, report.messages, report.chunks,
               report.compression.empty() ? "uncompressed" : report.compression,
               static_cast<double>(std::filesystem::file_size(report.file)) / 1e6, wall);
  }
}

}  // namespace

int export_run(const ExportOptions& options) {
  if (!options.mcap) {
    fmt::print(stderr, "barsim export: expected --mcap, the format to write (the only one barsim exports)\n");
    return kExitInvalidInput;
  }
  try {
    write_mcap(options, "export");
  } catch (const std::exception& e) {
    fmt::print(stderr, "barsim export: {}\n", e.what());
    return kExitInvalidInput;
  }
  return kExitOk;
}

int export_after_run(const std::filesystem::path& directory, const std::string& command, bool quiet, int status) {
  try {
    write_mcap(ExportOptions{directory, true, {}, quiet}, command);
  } catch (const std::exception& e) {
    fmt::print(stderr, "barsim {}: writing {}/run.mcap failed: {}\n", command, directory.string(), e.what());
    return status == kExitOk ? kExitFailure : status;
  }
  return status;
}

}  // namespace barsim::cli
