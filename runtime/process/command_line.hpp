// The command line of every barsim program: a thin layer over CLI11, so that
// CLI11 (a large header-only library) is compiled in one translation unit
// instead of in every program's main. Its help pages read like a man page
// (runtime/process/help_page.hpp): every option with its argument in words and a
// sentence with its unit and its default, the default taken from the bound
// variable's value before parsing; every program has --version.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "runtime/process/help_page.hpp"
#include "runtime/transport/middleware.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace barsim::dds {

struct NodeOptions;
class HelpFormatter;

/// What a value must be (checked while parsing; a bad value exits 2 with CLI11's message).
struct Check {
  enum class Kind {
    kNone,
    kPositive,
    kNonNegative,
    kRange,
    kExistingFile,
    kExistingDirectory,
    kCustom
  } kind = Kind::kNone;
  double low = 0.0, high = 0.0;
  std::function<std::string(const std::string&)> problem;  ///< kCustom: "" if the text is valid, else why not
  static Check positive() { return {Kind::kPositive, 0, 0, {}}; }
  static Check non_negative() { return {Kind::kNonNegative, 0, 0, {}}; }
  static Check range(double lo, double hi) { return {Kind::kRange, lo, hi, {}}; }
  static Check existing_file() { return {Kind::kExistingFile, 0, 0, {}}; }
  static Check existing_directory() { return {Kind::kExistingDirectory, 0, 0, {}}; }
  static Check custom(std::function<std::string(const std::string&)> f) { return {Kind::kCustom, 0, 0, std::move(f)}; }
};

/// What an option's number is measured in: the symbol its default is printed
/// with, and the word for its argument.
struct Unit {
  std::string symbol;
  std::string argument;
  static Unit seconds() { return {"s", "SECONDS"}; }
  static Unit degrees() { return {"deg", "DEGREES"}; }
  static Unit newtons() { return {"N", "NEWTONS"}; }
  static Unit days() { return {"days", "DAYS"}; }
};

/// An option's help is a sentence; the page adds its argument (FILE, N,
/// VALUE, or the unit's word), its default (the bound variable's value, with
/// the unit) or "required". A valued option that has neither a default nor
/// required() is a programming error: parse() throws std::logic_error.
class CommandLine {
 public:
  explicit CommandLine(const std::string& description);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  CommandLine& option(const std::string& name, double& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::optional<double>& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, int& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::optional<int>& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::optional<std::uint64_t>& value, const std::string& help,
                      Check check = {});
  CommandLine& option(const std::string& name, std::int64_t& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::size_t& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::string& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::filesystem::path& value, const std::string& help, Check check = {});
  /// Repeatable: every occurrence is appended.
  CommandLine& option(const std::string& name, std::vector<std::string>& value, const std::string& help,
                      Check check = {});
  /// One of the given names (case-insensitive); the argument is the names,
  /// the default value's name the default.
  template <class Enum>
  CommandLine& choice(const std::string& name, Enum& value, const std::vector<std::pair<std::string, Enum>>& names,
                      const std::string& help) {
    std::vector<std::pair<std::string, int>> numbers;
    for (const auto& [word, v] : names) numbers.emplace_back(word, static_cast<int>(v));
    choice(
        name, [&value](int v) { value = static_cast<Enum>(v); }, numbers, help);
    for (const auto& [word, v] : names)
      if (v == value) defaults_to(word);
    return *this;
  }
  CommandLine& flag(const std::string& name, bool& value, const std::string& help);
  /// --dds: one of kMiddlewares by name.
  CommandLine& middleware(Middleware& value, const std::string& help);
  /// --dds where none given means something else (say so with defaults_to).
  CommandLine& middleware(std::optional<Middleware>& value, const std::string& help);
  /// The last option or positional added must be given.
  CommandLine& required();
  /// The last option's number is in this unit.
  CommandLine& unit(const Unit& unit);
  /// The last option's value in words (DIR, ROLE=IMPL, KEY=LO:HI:N), instead of its type's.
  CommandLine& argument(const std::string& words);
  /// The last option's default in words, where its value before parsing
  /// cannot say it: an empty value that means "$BARSIM_DDS, else cyclone",
  /// a 0 that means "one per core".
  CommandLine& defaults_to(const std::string& words);
  /// A command line for the examples at the end of the help page, and what it does.
  CommandLine& example(const std::string& command, const std::string& what);
  /// The SCENARIO positional, required.
  CommandLine& scenario(std::filesystem::path& file, Check check = {});
  /// --out DIR, required: the run directory to write.
  CommandLine& run_directory(std::filesystem::path& out);
  /// --duration: the scenario's [simulation] duration overridden.
  CommandLine& duration(std::optional<double>& seconds);
  /// --seed N: overrides [scenario] seed.
  CommandLine& seed(std::optional<std::uint64_t>& seed);
  /// --domain, --run-id, --dds-config, --clock, --startup-timeout,
  /// --step-timeout, --duration, --liveliness-lease and the SCENARIO positional.
  CommandLine& node_options(NodeOptions& options);

  /// A subcommand; exactly one must be given when any is defined.
  CommandLine& subcommand(const std::string& name, const std::string& help);
  /// At most one of the subcommands, and none needed: the command runs by
  /// itself too (after its subcommands are declared).
  CommandLine& subcommands_optional();
  bool chosen() const;

  /// Parses; returns the status to exit with (0 after --help or --version, 2 on a bad
  /// command line, with the message printed), or nothing to go on.
  std::optional<int> parse(int argc, char** argv);

 private:
  CommandLine(CLI::App* app, HelpFormatter* help);
  CommandLine& choice(const std::string& name, std::function<void(int)> set,
                      const std::vector<std::pair<std::string, int>>& names, const std::string& help);
  /// Adds the option and records its help: the type's argument word, the value's text before parsing.
  template <class T>
  CommandLine& add(const std::string& name, T& value, const std::string& help, const Check& check);
  struct Owned;
  std::unique_ptr<Owned> owned_;  ///< the root's app; null for a subcommand
  CLI::App* app_;
  HelpFormatter* help_;          ///< the root's; every page's options
  CLI::Option* last_ = nullptr;  ///< the option added last
  std::vector<Example> examples_;
  std::vector<std::unique_ptr<CommandLine>> subcommands_;
};

}  // namespace barsim::dds
