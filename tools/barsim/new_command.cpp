// barsim new: a scenario file to start from, copied from a shipped one
// (scenarios/*.toml; by default scenarios/new.toml, the commented template).
// An installed barsim copies its prefix's share/barsim/scenarios, one run
// from the build tree the source tree's scenarios/.
#include <fmt/format.h>

#include <algorithm>
#include <system_error>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

namespace fs = std::filesystem;

/// <prefix>/share/barsim/scenarios beside an installed <prefix>/bin/barsim, else the source tree's.
fs::path shipped_scenarios() {
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  const fs::path installed = program.parent_path().parent_path() / "share/barsim/scenarios";
  if (!error && fs::is_directory(installed, error)) return installed;
  return BARSIM_SCENARIO_DIR;
}

/// The names of the shipped scenarios (their file names without .toml), sorted.
std::vector<std::string> shipped_names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

int list_shipped(const fs::path& dir) {
  for (const std::string& name : shipped_names(dir)) {
    fmt::print("{:<18} {}\n", name, load_scenario(dir / (name + ".toml")).description);
  }
  return kExitOk;
}

}  // namespace

int new_scenario(const NewOptions& options) {
  const fs::path dir = shipped_scenarios();
  if (options.list) return list_shipped(dir);
  if (options.file.empty()) throw dds::UsageError("barsim new needs the FILE to write (or --list)");
  const std::vector<std::string> names = shipped_names(dir);
  if (std::find(names.begin(), names.end(), options.from) == names.end()) {
    throw dds::UsageError(fmt::format("--from {}: there is no shipped scenario of that name in {}; expected one of {}",
                                      options.from, dir.string(), fmt::join(names, ", ")));
  }
  std::error_code error;
  if (fs::exists(options.file, error) && !options.force) {
    throw dds::UsageError(
        fmt::format("{} exists: barsim new does not overwrite a file (--force replaces it)", options.file.string()));
  }
  const fs::path source = dir / (options.from + ".toml");
  fs::copy_file(source, options.file, fs::copy_options::overwrite_existing, error);
  if (error) {
    throw dds::UsageError(fmt::format("cannot write {}: {}", options.file.string(), error.message()));
  }
  if (!options.quiet) {
    fmt::print("barsim new: wrote {} (a copy of {}); next: barsim analyze {}\n", options.file.string(), source.string(),
               options.file.string());
  }
  return kExitOk;
}

}  // namespace barsim::cli
