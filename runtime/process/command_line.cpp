#include "runtime/process/command_line.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "runtime/process/node.hpp"
#include "runtime/process/version.hpp"
#include "runtime/protocol/run_identity.hpp"

namespace barsim::dds {

/// CLI11's formatter, the options laid out by runtime/process/help_page.hpp: no type
/// tags, no "REQUIRED", positionals in capitals.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() {
    label("Positionals", "Arguments");
    label("SUBCOMMAND", "COMMAND");
  }

  /// Every option a CommandLine added, on any page.
  std::map<const CLI::Option*, OptionHelp> options;

  /// The help of an option as recorded, with CLI11's word on whether it is required.
  OptionHelp help_of(const CLI::Option* opt) const {
    OptionHelp h = options.at(opt);
    h.required = opt->get_required();
    return h;
  }

  std::string make_description(const CLI::App* app) const override { return wrap(app->get_description(), 0) + "\n"; }

  std::string make_option(const CLI::Option* opt, bool is_positional) const override {
    return entry(make_option_name(opt, is_positional) + make_option_opts(opt), make_option_desc(opt));
  }

  std::string make_option_name(const CLI::Option* opt, bool is_positional) const override {
    if (is_positional) return capitals(opt->get_name(true, false));
    return CLI::detail::find_and_replace(opt->get_name(false, true), ",", ", ");
  }

  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_positional() || !options.contains(opt)) return "";
    const std::string& argument = options.at(opt).argument;
    return argument.empty() ? "" : " " + argument;
  }

  /// -h and --version are CLI11's own: their sentence as it is.
  std::string make_option_desc(const CLI::Option* opt) const override {
    return options.contains(opt) ? help_of(opt).describe() : opt->get_description() + ".";
  }

  std::string make_option_usage(const CLI::Option* opt) const override {
    const std::string name = make_option_name(opt, true);
    return opt->get_required() ? name : "[" + name + "]";
  }

  std::string make_subcommand(const CLI::App* sub) const override {
    return two_columns("  " + sub->get_name(), sub->get_description(), kCommandColumn);
  }

 private:
  static constexpr std::size_t kCommandColumn = 14;

  static std::string capitals(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return s;
  }
};

struct CommandLine::Owned {
  explicit Owned(const std::string& description) : app(description), help(std::make_shared<HelpFormatter>()) {}
  CLI::App app;
  std::shared_ptr<HelpFormatter> help;
};

namespace {

/// The value of a bound variable before parsing, as the help prints it ("" if none).
std::string initial_text(double v) { return fmt::format("{}", v); }
std::string initial_text(int v) { return fmt::format("{}", v); }
std::string initial_text(std::int64_t v) { return fmt::format("{}", v); }
std::string initial_text(std::size_t v) { return fmt::format("{}", v); }
std::string initial_text(const std::string& v) { return v; }
std::string initial_text(const std::filesystem::path& v) { return v.string(); }
std::string initial_text(const std::vector<std::string>& v) { return fmt::format("{}", fmt::join(v, ", ")); }
template <class T>
std::string initial_text(const std::optional<T>& v) {
  return v ? initial_text(*v) : "";
}

/// The word for a value of this type in the help ("N", "FILE"), unless the option says another.
template <class T>
std::string argument_word() {
  if constexpr (std::is_same_v<T, std::filesystem::path>) return "FILE";
  if constexpr (std::is_floating_point_v<T> || std::is_same_v<T, std::optional<double>>) return "NUMBER";
  if constexpr (std::is_integral_v<T> || std::is_same_v<T, std::optional<int>> ||
                std::is_same_v<T, std::optional<std::uint64_t>>)
    return "N";
  return "VALUE";
}

void apply(CLI::Option* option, const Check& check) {
  switch (check.kind) {
    case Check::Kind::kNone:
      break;
    case Check::Kind::kPositive:
      option->check(CLI::PositiveNumber);
      break;
    case Check::Kind::kNonNegative:
      option->check(CLI::NonNegativeNumber);
      break;
    case Check::Kind::kRange:
      option->check(CLI::Range(check.low, check.high));
      break;
    case Check::Kind::kExistingFile:
      option->check(CLI::ExistingFile);
      break;
    case Check::Kind::kExistingDirectory:
      option->check(CLI::ExistingDirectory);
      break;
    case Check::Kind::kCustom:
      option->check(check.problem);
      break;
  }
}

}  // namespace

CommandLine::CommandLine(const std::string& description)
    : owned_(std::make_unique<Owned>(description)), app_(&owned_->app), help_(owned_->help.get()) {
  app_->formatter(owned_->help);  // before any subcommand: they take their parent's
  app_->set_help_flag("-h,--help", "Print this help and exit");
  app_->set_version_flag(
      "--version", [app = app_] { return version_line(app->get_name()); },
      "Print the program's version and the git description of its sources, and exit");
}

CommandLine::CommandLine(CLI::App* app, HelpFormatter* help) : app_(app), help_(help) {}

CommandLine::~CommandLine() = default;

template <class T>
CommandLine& CommandLine::add(const std::string& name, T& value, const std::string& help, const Check& check) {
  CLI::Option* o = app_->add_option(name, value, help);
  apply(o, check);
  OptionHelp& h = help_->options[o];
  h.sentence = help;
  h.argument = argument_word<T>();
  h.initial_value = initial_text(value);
  h.repeatable = std::is_same_v<T, std::vector<std::string>>;
  last_ = o;
  return *this;
}

#define BARSIM_OPTION(Type)                                                                                      \
  CommandLine& CommandLine::option(const std::string& name, Type& value, const std::string& help, Check check) { \
    return add(name, value, help, check);                                                                        \
  }
BARSIM_OPTION(double)
BARSIM_OPTION(std::optional<double>)
BARSIM_OPTION(int)
BARSIM_OPTION(std::optional<int>)
BARSIM_OPTION(std::optional<std::uint64_t>)
BARSIM_OPTION(std::int64_t)
BARSIM_OPTION(std::size_t)
BARSIM_OPTION(std::string)
BARSIM_OPTION(std::filesystem::path)
BARSIM_OPTION(std::vector<std::string>)
#undef BARSIM_OPTION

CommandLine& CommandLine::choice(const std::string& name, std::function<void(int)> set,
                                 const std::vector<std::pair<std::string, int>>& names, const std::string& help) {
  CLI::Option* o = app_->add_option_function<int>(name, std::move(set), help)
                       ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
  std::vector<std::string> words;
  for (const auto& [word, number] : names) words.push_back(word);
  help_->options[o] = {.sentence = help, .argument = fmt::format("{}", fmt::join(words, "|"))};
  last_ = o;
  return *this;
}

CommandLine& CommandLine::flag(const std::string& name, bool& value, const std::string& help) {
  last_ = app_->add_flag(name, value, help);
  help_->options[last_] = {.sentence = help};
  return *this;
}

CommandLine& CommandLine::required() {
  last_->required();
  return *this;
}

CommandLine& CommandLine::unit(const Unit& unit) {
  OptionHelp& h = help_->options.at(last_);
  h.unit = unit.symbol;
  h.argument = unit.argument;
  return *this;
}

CommandLine& CommandLine::argument(const std::string& words) {
  help_->options.at(last_).argument = words;
  return *this;
}

CommandLine& CommandLine::defaults_to(const std::string& words) {
  help_->options.at(last_).default_words = words;
  return *this;
}

CommandLine& CommandLine::example(const std::string& command, const std::string& what) {
  examples_.push_back({command, what});
  app_->footer(examples_section(examples_));
  return *this;
}

namespace {

std::vector<std::pair<std::string, Middleware>> middleware_names() {
  std::vector<std::pair<std::string, Middleware>> names;
  for (const Middleware m : kMiddlewares) names.emplace_back(middleware_name(m), m);
  return names;
}

}  // namespace

CommandLine& CommandLine::middleware(Middleware& value, const std::string& help) {
  return choice("--dds", value, middleware_names(), help);
}

CommandLine& CommandLine::middleware(std::optional<Middleware>& value, const std::string& help) {
  std::vector<std::pair<std::string, int>> names;
  for (const auto& [word, m] : middleware_names()) names.emplace_back(word, static_cast<int>(m));
  return choice(
      "--dds", [&value](int m) { value = static_cast<Middleware>(m); }, names, help);
}

CommandLine& CommandLine::scenario(std::filesystem::path& file, Check check) {
  return option("scenario", file, "The scenario file (TOML, docs/scenario.md)", std::move(check)).required();
}

CommandLine& CommandLine::run_directory(std::filesystem::path& out) {
  return option("--out", out, "The run directory to write, created if missing").argument("DIR").required();
}

CommandLine& CommandLine::duration(std::optional<double>& seconds) {
  return option("--duration", seconds, "How long to run, in simulated time", Check::positive())
      .unit(Unit::seconds())
      .defaults_to("[simulation] duration of the scenario");
}

CommandLine& CommandLine::seed(std::optional<std::uint64_t>& seed) {
  return option("--seed", seed,
                fmt::format("The key of every random stream (the sensors' noise), an integer from 0 to {}", kMaxSeed))
      .defaults_to("[scenario] seed of the scenario, else 0");
}

CommandLine& CommandLine::node_options(NodeOptions& o) {
  scenario(o.scenario, Check::existing_file());
  option("--domain", o.domain, "The DDS domain id, 0 to 230", Check::range(0, 230)).argument("ID");
  option("--run-id", o.run_id, "The run to take part in", Check::custom(run_id_problem))
      .argument("ID")
      .defaults_to("$BARSIM_RUN_ID; else the supervisor makes a new run and the others join the one run on the domain");
  middleware(o.middleware, "The middleware").defaults_to("$BARSIM_DDS, else cyclone");
  option("--dds-config", o.middleware_config,
         "The middleware's configuration for the middleware --dds chose: a file, or the NAME of the project's "
         "config/cyclonedds-NAME.xml and config/fastdds-NAME.xml (loopback, shm or compose)",
         Check::custom(middleware_config_problem))
      .argument("FILE|NAME")
      .defaults_to("$BARSIM_DDS_CONFIG, else loopback");
  option("--security", o.security,
         "DDS Security (Cyclone DDS only, docs/security.md): a directory barsim security init made; this process "
         "uses its role's identity and permissions",
         Check::existing_directory())
      .argument("DIR")
      .defaults_to("$BARSIM_SECURITY, else none");
  choice("--clock", o.clock, {{"lockstep", ClockMode::kLockstep}, {"realtime", ClockMode::kRealtime}},
         "Lockstep (every step waits for every answer) or realtime (docs/runtime.md)");
  option("--startup-timeout", o.startup_timeout, "How long to wait, in wall-clock time, for the others to appear",
         Check::positive())
      .unit(Unit::seconds());
  option("--step-timeout", o.step_timeout, "How long to wait, in wall-clock time, for one step's answer",
         Check::positive())
      .unit(Unit::seconds());
  duration(o.duration);
  seed(o.seed);
  option("--liveliness-lease", o.liveliness_lease,
         "The liveliness lease of this process's status, 0.05 to 60: the others notice its death within about this",
         Check::range(0.05, 60.0))
      .unit(Unit::seconds());
  option("--rt-priority", o.rt_priority,
         "Hard real time: SCHED_FIFO at this priority, 1 to 99, for the threads that carry the step, memory locked "
         "(for the plant and the agents; barsim run passes it to them only). Without the privilege (CAP_SYS_NICE) it "
         "says so once and runs as without it",
         Check::range(1, 99))
      .defaults_to("none, the normal scheduler");
  return *this;
}

CommandLine& CommandLine::subcommand(const std::string& name, const std::string& help) {
  app_->require_subcommand(1);
  CLI::App* sub = app_->add_subcommand(name, help);
  sub->group("Commands");
  sub->footer("");  // the examples are the root's
  subcommands_.push_back(std::unique_ptr<CommandLine>(new CommandLine(sub, help_)));
  return *subcommands_.back();
}

CommandLine& CommandLine::subcommands_optional() {
  app_->require_subcommand(0, 1);
  return *this;
}

bool CommandLine::chosen() const { return app_->parsed(); }

std::optional<int> CommandLine::parse(int argc, char** argv) {
  for (const auto& [option, help] : help_->options)
    if (!help_->help_of(option).complete())
      throw std::logic_error(fmt::format("{}: {} has no default for its help: give it defaults_to() or required()",
                                         argv[0], option->get_name()));
  // The page's usage line and --version name the program, not the path it was started by.
  app_->name(std::filesystem::path(argv[0]).filename().string());
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app_->exit(e);
    return status == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace barsim::dds
