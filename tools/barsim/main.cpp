// barsim: the umbrella command line (new, analyze, sim, run, plot, animate, watch, map, security, dds-config).
#include "tools/barsim/command_runner.hpp"

int main(int argc, char** argv) { return barsim::cli::CommandRunner().main(argc, argv); }
