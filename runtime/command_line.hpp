// The command line of every barsim program: a thin layer over CLI11, so that
// CLI11 (a large header-only library) is compiled in one translation unit
// instead of in every program's main.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/middleware.hpp"

namespace CLI {
class App;
}

namespace barsim::dds {

struct NodeOptions;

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
  CommandLine& option(const std::string& name, std::int64_t& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::size_t& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::string& value, const std::string& help, Check check = {});
  CommandLine& option(const std::string& name, std::filesystem::path& value, const std::string& help, Check check = {});
  /// Repeatable: every occurrence is appended.
  CommandLine& option(const std::string& name, std::vector<std::string>& value, const std::string& help,
                      Check check = {});
  /// One of the given names (case-insensitive); set receives its number.
  CommandLine& choice(const std::string& name, std::function<void(int)> set, const std::map<std::string, int>& names,
                      const std::string& help);
  CommandLine& flag(const std::string& name, bool& value, const std::string& help);
  /// --dds: one of kMiddlewares by name.
  CommandLine& middleware(std::function<void(Middleware)> set, const std::string& help);
  /// The last option or positional added must be given.
  CommandLine& required();
  /// --domain, --run-id, --dds-config, --clock, --startup-timeout,
  /// --step-timeout, --duration, --liveliness-lease and the SCENARIO positional.
  CommandLine& node_options(NodeOptions& options);

  /// A subcommand; exactly one must be given when any is defined.
  CommandLine& subcommand(const std::string& name, const std::string& help);
  bool chosen() const;

  /// Parses; returns the status to exit with (0 after --help, 2 on a bad
  /// command line, with the message printed), or nothing to go on.
  std::optional<int> parse(int argc, char** argv);

 private:
  CommandLine(CLI::App* app);
  struct Owned;
  std::unique_ptr<Owned> owned_;  ///< the root's app; null for a subcommand
  CLI::App* app_;
  void* last_ = nullptr;  ///< the CLI::Option added last
  std::vector<std::unique_ptr<CommandLine>> subcommands_;
};

}  // namespace barsim::dds
