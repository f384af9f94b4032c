#include "runtime/command_line.hpp"

#include <CLI/CLI.hpp>

#include "runtime/node.hpp"
#include "runtime/run_identity.hpp"

namespace barsim::dds {

struct CommandLine::Owned {
  explicit Owned(const std::string& description) : app(description) {}
  CLI::App app;
};

namespace {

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
    : owned_(std::make_unique<Owned>(description)), app_(&owned_->app) {}

CommandLine::CommandLine(CLI::App* app) : app_(app) {}

CommandLine::~CommandLine() = default;

#define BARSIM_OPTION(Type)                                                                                      \
  CommandLine& CommandLine::option(const std::string& name, Type& value, const std::string& help, Check check) { \
    CLI::Option* o = app_->add_option(name, value, help);                                                        \
    apply(o, check);                                                                                             \
    last_ = o;                                                                                                   \
    return *this;                                                                                                \
  }
BARSIM_OPTION(double)
BARSIM_OPTION(std::optional<double>)
BARSIM_OPTION(int)
BARSIM_OPTION(std::optional<int>)
BARSIM_OPTION(std::int64_t)
BARSIM_OPTION(std::size_t)
BARSIM_OPTION(std::string)
BARSIM_OPTION(std::filesystem::path)
BARSIM_OPTION(std::vector<std::string>)
#undef BARSIM_OPTION

CommandLine& CommandLine::choice(const std::string& name, std::function<void(int)> set,
                                 const std::map<std::string, int>& names, const std::string& help) {
  CLI::Option* o = app_->add_option_function<int>(name, std::move(set), help)
                       ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
  last_ = o;
  return *this;
}

CommandLine& CommandLine::flag(const std::string& name, bool& value, const std::string& help) {
  last_ = app_->add_flag(name, value, help);
  return *this;
}

CommandLine& CommandLine::required() {
  static_cast<CLI::Option*>(last_)->required();
  return *this;
}

CommandLine& CommandLine::middleware(std::function<void(Middleware)> set, const std::string& help) {
  std::map<std::string, int> names;
  for (const Middleware m : kMiddlewares) names.emplace(middleware_name(m), static_cast<int>(m));
  return choice(
      "--dds", [set = std::move(set)](int m) { set(static_cast<Middleware>(m)); }, names, help);
}

CommandLine& CommandLine::node_options(NodeOptions& o) {
  option("scenario", o.scenario, "Scenario file (TOML)", Check::existing_file()).required();
  option("--domain", o.domain, "DDS domain id", Check::range(0, 230));
  option("--run-id", o.run_id,
         "The run to take part in (default: $BARSIM_RUN_ID; else the supervisor makes one and the others join the one "
         "run on the domain)",
         Check::custom(run_id_problem));
  middleware([&o](Middleware m) { o.middleware = m; },
             "The middleware: cyclone or fastdds (default: $BARSIM_DDS, else cyclone)");
  option("--dds-config", o.middleware_config,
         "The middleware's configuration: a file, or the name NAME of the project's config/cyclonedds-NAME.xml and "
         "config/fastdds-NAME.xml, for the middleware --dds chose: loopback (the default) or compose (default: "
         "$BARSIM_DDS_CONFIG, else loopback)",
         Check::custom(middleware_config_problem));
  option("--security", o.security,
         "DDS Security: a directory barsim security init made; this process uses its role's identity and "
         "permissions (Cyclone DDS only; default: $BARSIM_SECURITY, else none; docs/security.md)",
         Check::existing_directory());
  choice(
      "--clock", [&o](int clock) { o.clock = static_cast<ClockMode>(clock); },
      {{"lockstep", static_cast<int>(ClockMode::kLockstep)}, {"realtime", static_cast<int>(ClockMode::kRealtime)}},
      "lockstep (default) or realtime");
  option("--startup-timeout", o.startup_timeout, "Wall-clock bound for the others to appear [s]", Check::positive());
  option("--step-timeout", o.step_timeout, "Wall-clock bound for one step's answer [s]", Check::positive());
  option("--duration", o.duration, "Override [simulation] duration [s]", Check::positive());
  option("--liveliness-lease", o.liveliness_lease,
         "Liveliness lease of this process's status [s]: the others notice its death within about this",
         Check::range(0.05, 60.0));
  option("--rt-priority", o.rt_priority,
         "Hard real time: SCHED_FIFO at this priority (1-99) for the threads that carry the step, memory locked "
         "(for the plant and the agents; barsim run passes it to them only). Without the privilege "
         "(CAP_SYS_NICE) it says so once and runs as without it",
         Check::range(1, 99));
  return *this;
}

CommandLine& CommandLine::subcommand(const std::string& name, const std::string& help) {
  app_->require_subcommand(1);
  subcommands_.push_back(std::unique_ptr<CommandLine>(new CommandLine(app_->add_subcommand(name, help))));
  return *subcommands_.back();
}

bool CommandLine::chosen() const { return app_->parsed(); }

std::optional<int> CommandLine::parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app_->exit(e);
    return status == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace barsim::dds
