// The command line's help page and --version: the defaults come from the
// bound variables, the parser's notation stays out, an option without a
// default is refused.
#include "runtime/process/command_line.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "runtime/process/version.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::dds {
namespace {

/// What parse() prints and returns for these arguments (the program's name first).
struct Parsed {
  std::optional<int> status;
  std::string out;
};
Parsed parse(CommandLine& command_line, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  try {
    const std::optional<int> status = command_line.parse(static_cast<int>(argv.size()), argv.data());
    return {status, testing::internal::GetCapturedStdout()};
  } catch (...) {
    testing::internal::GetCapturedStdout();
    throw;
  }
}

struct Options {
  std::filesystem::path scenario;
  double timeout = 2.5;
  std::optional<double> duration;
  ClockMode clock = ClockMode::kRealtime;
  std::vector<std::string> peers;
  bool quiet = false;
};

void define(CommandLine& c, Options& o) {
  c.scenario(o.scenario)
      .option("--timeout", o.timeout, "How long to wait", Check::positive())
      .unit(Unit::seconds())
      .duration(o.duration)
      .choice("--clock", o.clock, {{"lockstep", ClockMode::kLockstep}, {"realtime", ClockMode::kRealtime}}, "The clock")
      .option("--peer", o.peers, "Another host")
      .argument("ADDRESS")
      .flag("--quiet", o.quiet, "Print nothing but errors")
      .example("prog a.toml --timeout 1", "Wait a second.");
}

/// The test's command line on o, given these arguments.
Parsed parse_options(Options& o, std::vector<std::string> args) {
  CommandLine c("prog: a test");
  define(c, o);
  return parse(c, std::move(args));
}

TEST(CommandLine, TheHelpPageListsEachOptionWithItsArgumentAndASentenceWithItsDefault) {
  Options o;
  const Parsed p = parse_options(o, {"/some/where/prog", "--help"});
  EXPECT_EQ(p.status, 0);
  EXPECT_EQ(p.out,
            "prog: a test\n"
            "\n"
            "Usage: prog [OPTIONS] SCENARIO\n"
            "\n"
            "Arguments:\n"
            "  SCENARIO\n"
            "        The scenario file (TOML, docs/scenario.md) (required).\n"
            "\n"
            "Options:\n"
            "  -h, --help\n"
            "        Print this help and exit.\n"
            "  --version\n"
            "        Print the program's version and the git description of its sources, and\n"
            "        exit.\n"
            "  --timeout SECONDS\n"
            "        How long to wait (default: 2.5 s).\n"
            "  --duration SECONDS\n"
            "        How long to run, in simulated time (default: [simulation] duration of\n"
            "        the scenario).\n"
            "  --clock lockstep|realtime\n"
            "        The clock (default: realtime).\n"
            "  --peer ADDRESS\n"
            "        Another host (repeatable; default: none).\n"
            "  --quiet\n"
            "        Print nothing but errors.\n"
            "\n"
            "Examples:\n"
            "  prog a.toml --timeout 1\n"
            "        Wait a second.\n");
}

TEST(CommandLine, TheDefaultIsTheVariablesValueBeforeParsing) {
  Options o;
  o.timeout = 0.05;
  o.clock = ClockMode::kLockstep;
  const std::string out = parse_options(o, {"prog", "--help"}).out;
  EXPECT_NE(out.find("How long to wait (default: 0.05 s)."), std::string::npos) << out;
  EXPECT_NE(out.find("The clock (default: lockstep)."), std::string::npos) << out;
}

TEST(CommandLine, ParsingStillSetsTheVariables) {
  Options o;
  const std::filesystem::path file = BARSIM_SOURCE_DIR "/scenarios/experiment.toml";
  const Parsed p = parse_options(o, {"prog", file.string(), "--timeout", "4", "--clock", "LockStep", "--peer", "a",
                                     "--peer", "b", "--duration", "3"});
  EXPECT_EQ(p.status, std::nullopt);
  EXPECT_EQ(o.scenario, file);
  EXPECT_EQ(o.timeout, 4.0);
  EXPECT_EQ(o.clock, ClockMode::kLockstep);
  EXPECT_EQ(o.peers, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(o.duration, 3.0);
}

TEST(CommandLine, AnOptionWithNeitherADefaultNorRequiredIsRefused) {
  std::optional<double> speed;
  CommandLine c("prog: a test");
  c.option("--speed", speed, "How fast");
  EXPECT_THROW(parse(c, {"prog"}), std::logic_error);
  c.defaults_to("as recorded");
  EXPECT_EQ(parse(c, {"prog"}).status, std::nullopt);
}

TEST(CommandLine, VersionNamesTheProgramTheProjectVersionAndTheGitDescription) {
  Options o;
  const Parsed p = parse_options(o, {"/some/where/prog", "--version"});
  EXPECT_EQ(p.status, 0);
  EXPECT_EQ(p.out, version_line("prog") + "\n");
  const std::string git = kGitDescription;
  EXPECT_EQ(version_line("prog"),
            "prog " + std::string(kVersion) + (git.empty() ? " (git: unknown)" : " (git " + git + ")"));
}

TEST(CommandLine, ASubcommandsPageUsesTheSameLayout) {
  CommandLine c("prog: a test");
  std::filesystem::path out;
  c.subcommand("make", "Make a thing").run_directory(out);
  const Parsed root = parse(c, {"prog", "--help"});
  EXPECT_NE(root.out.find("Usage: prog [OPTIONS] COMMAND\n"), std::string::npos) << root.out;
  EXPECT_NE(root.out.find("Commands:\n  make        Make a thing\n"), std::string::npos) << root.out;
  CommandLine d("prog: a test");
  d.subcommand("make", "Make a thing").run_directory(out);
  const Parsed sub = parse(d, {"prog", "make", "--help"});
  EXPECT_NE(sub.out.find("Usage: prog make [OPTIONS]\n"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("  --out DIR\n        The run directory to write, created if missing (required).\n"),
            std::string::npos)
      << sub.out;
}

}  // namespace
}  // namespace barsim::dds
