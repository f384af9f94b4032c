// barsim animate and barsim watch: the 3D scene of a run directory, drawn by
// barsim-animate and barsim-watch (tools/plot/barsim_animate.py and
// barsim_watch.py, with Debian's python3-matplotlib, ffmpeg and python3-tk).
#include <fmt/format.h>

#include <initializer_list>
#include <utility>

#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

using Options = std::initializer_list<std::pair<const char*, std::string>>;

/// The script's command line: its run directory, then each option and value.
std::vector<std::string> script_argv(const std::string& script, const std::filesystem::path& directory,
                                     Options options) {
  std::vector<std::string> argv{sibling_program(script).string(), directory.string()};
  for (const auto& [name, value] : options) argv.insert(argv.end(), {name, value});
  return argv;
}

/// The script's exit status as barsim's: 0, 1 (a watched run that failed), else 2.
int forwarded(const std::vector<std::string>& argv) {
  const int status = run_program(argv);
  return status == kExitOk || status == kExitFailure ? status : kExitInvalidInput;
}

}  // namespace

int animate(const AnimateOptions& o) {
  auto argv = script_argv("barsim-animate", o.directory,
                          {{"--view", o.view},
                           {"--speed", fmt::format("{}", o.speed)},
                           {"--fps", fmt::format("{}", o.fps)},
                           {"--size", o.size}});
  if (o.from) argv.insert(argv.end(), {"--from", fmt::format("{}", *o.from)});
  if (o.to) argv.insert(argv.end(), {"--to", fmt::format("{}", *o.to)});
  if (o.gif) argv.push_back("--gif");
  if (o.quiet) argv.push_back("--quiet");
  return forwarded(argv);
}

int watch(const WatchOptions& o) {
  auto argv = script_argv("barsim-watch", o.directory,
                          {{"--view", o.view},
                           {"--fps", fmt::format("{}", o.fps)},
                           {"--wait", fmt::format("{}", o.wait)},
                           {"--stall", fmt::format("{}", o.stall)}});
  if (o.hold) argv.push_back("--hold");
  return forwarded(argv);
}

}  // namespace barsim::cli
