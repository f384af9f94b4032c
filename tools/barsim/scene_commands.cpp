// barsim animate and barsim watch: the 3D scene of a run directory, drawn by
// barsim-animate and barsim-watch (tools/plot/barsim_animate.py and
// barsim_watch.py, with Debian's python3-matplotlib, ffmpeg and python3-tk).
#include <fmt/format.h>

#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

/// The script's exit status as barsim's: 0, 1 (a watched run that failed), else 2.
int forwarded(const std::vector<std::string>& argv) {
  const int status = run_program(argv);
  return status == kExitOk || status == kExitFailure ? status : kExitInvalidInput;
}

}  // namespace

int animate(const AnimateOptions& o) {
  std::vector<std::string> argv{sibling_program("barsim-animate").string(),
                                o.directory.string(),
                                "--view",
                                o.view,
                                "--speed",
                                fmt::format("{}", o.speed),
                                "--fps",
                                fmt::format("{}", o.fps),
                                "--size",
                                o.size};
  if (o.from) argv.insert(argv.end(), {"--from", fmt::format("{}", *o.from)});
  if (o.to) argv.insert(argv.end(), {"--to", fmt::format("{}", *o.to)});
  if (o.gif) argv.push_back("--gif");
  if (o.quiet) argv.push_back("--quiet");
  return forwarded(argv);
}

int watch(const WatchOptions& o) {
  std::vector<std::string> argv{sibling_program("barsim-watch").string(),
                                o.directory.string(),
                                "--view",
                                o.view,
                                "--fps",
                                fmt::format("{}", o.fps),
                                "--wait",
                                fmt::format("{}", o.wait),
                                "--stall",
                                fmt::format("{}", o.stall)};
  if (o.hold) argv.push_back("--hold");
  return forwarded(argv);
}

}  // namespace barsim::cli
