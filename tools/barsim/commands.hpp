// The barsim subcommands. Each returns the process exit status; errors are
// thrown and reported by main.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace barsim::cli {

/// Exit statuses shared by every barsim program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;          ///< the run failed
inline constexpr int kExitInvalidInput = 2;     ///< bad scenario or arguments; nothing started
inline constexpr int kExitRefusedUnstable = 3;  ///< the gains violate the stability analysis

struct AnalyzeOptions {
  std::filesystem::path scenario;
  bool json = false;
};
int analyze(const AnalyzeOptions& options);

struct SimOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;
  std::optional<double> duration;  ///< overrides [simulation] duration [s]
  bool allow_unstable = false;
  bool quiet = false;
};
int sim(const SimOptions& options);

}  // namespace barsim::cli
