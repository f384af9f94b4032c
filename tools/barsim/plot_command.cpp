// barsim plot: the figures of a run directory, drawn by barsim-plot
// (tools/plot/barsim_plot.py, with Debian's python3-matplotlib).
#include <fmt/format.h>

#include <cstdio>

#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {

int plot(const PlotOptions& options) {
  std::vector<std::string> argv{sibling_program("barsim-plot").string(), options.directory.string()};
  if (options.quiet) argv.push_back("--quiet");
  const int status = run_program(argv);
  return status == 0 ? kExitOk : kExitInvalidInput;
}

int plot_after_run(const std::filesystem::path& directory, const std::string& command, bool quiet) {
  if (plot(PlotOptions{directory, quiet}) == kExitOk) return kExitOk;
  fmt::print(stderr,
             "barsim {}: the run completed, but drawing its figures failed (see above; --no-plots skips them)\n",
             command);
  return kExitFailure;
}

}  // namespace barsim::cli
