#include "runtime/process/node_options.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "runtime/protocol/exit_status.hpp"
#include "runtime/protocol/run_identity.hpp"

namespace barsim::dds {
namespace {

std::filesystem::path given_security(const NodeOptions& options) {
  if (!options.security.empty()) return options.security;
  if (const char* env = std::getenv("BARSIM_SECURITY"); env != nullptr && *env != '\0') return env;
  return {};
}

std::string given_run_id(const NodeOptions& options) {
  if (!options.run_id.empty()) return options.run_id;
  const char* env = std::getenv("BARSIM_RUN_ID");
  if (env == nullptr || *env == '\0') return "";
  if (const std::string problem = run_id_problem(env); !problem.empty()) {
    throw UsageError(fmt::format("$BARSIM_RUN_ID: {}", problem));
  }
  return env;
}

Middleware chosen_middleware(const NodeOptions& options) {
  if (options.middleware) return *options.middleware;
  const char* env = std::getenv("BARSIM_DDS");
  if (env == nullptr || *env == '\0') return Middleware::kCyclone;
  if (const auto named = middleware_named(env)) return *named;
  throw UsageError(fmt::format("$BARSIM_DDS is \"{}\": expected cyclone or fastdds", env));
}

std::string given_middleware_config(const NodeOptions& options) {
  if (!options.middleware_config.empty()) return options.middleware_config;
  if (const char* env = std::getenv("BARSIM_DDS_CONFIG"); env != nullptr && *env != '\0') return env;
  return "loopback";
}

}  // namespace

bool names_a_config(const std::string& value) {
  return !value.empty() && value.find('/') == std::string::npos && !value.ends_with(".xml");
}

std::string middleware_config_problem(const std::string& value) {
  if (names_a_config(value)) return "";
  std::error_code error;
  if (std::filesystem::is_regular_file(value, error)) return "";
  return fmt::format("{} is neither a file nor a configuration's name (loopback, shm, compose)", value);
}

std::filesystem::path named_config(const std::string& name, Middleware middleware) {
  const std::string file =
      fmt::format("{}-{}.xml", middleware == Middleware::kFastdds ? "fastdds" : "cyclonedds", name);
  // An installed program (cmake --install, the container image) finds its
  // prefix's copy: <prefix>/bin/<program>, <prefix>/share/barsim/config/.
  std::error_code error;
  std::filesystem::path dir = BARSIM_CONFIG_DIR;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = program.parent_path().parent_path() / "share/barsim/config";
    if (std::filesystem::exists(installed / file, error)) return installed / file;
    if (std::filesystem::is_directory(installed, error)) dir = installed;
  }
  if (std::filesystem::exists(dir / file, error)) return dir / file;
  throw UsageError(
      fmt::format("there is no configuration named \"{}\" for {} ({} does not exist); give a file or "
                  "one of the names of config/ (loopback, shm, compose)",
                  name, middleware == Middleware::kFastdds ? "Fast DDS" : "Cyclone DDS", (dir / file).string()));
}

std::string read_middleware_config(const std::filesystem::path& path, Middleware middleware) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(
        fmt::format("cannot read the DDS configuration {}: barsim never runs on a middleware's "
                    "defaults; give --dds-config or BARSIM_DDS_CONFIG",
                    path.string()));
  }
  std::stringstream read;
  read << in.rdbuf();
  const std::string text = read.str();
  // Each middleware's file has its own root element: <CycloneDDS>, <dds> (or <profiles>) for Fast DDS.
  const bool cyclone = text.find("<CycloneDDS") != std::string::npos;
  const bool fastdds = text.find("<dds") != std::string::npos || text.find("<profiles") != std::string::npos;
  if ((middleware == Middleware::kFastdds && cyclone && !fastdds) ||
      (middleware == Middleware::kCyclone && fastdds && !cyclone)) {
    throw UsageError(
        fmt::format("{} is a configuration of {}, but this process runs on {}: give --dds-config (or "
                    "BARSIM_DDS_CONFIG) a file of the middleware --dds chose",
                    path.string(), cyclone ? "Cyclone DDS" : "Fast DDS",
                    middleware == Middleware::kFastdds ? "Fast DDS" : "Cyclone DDS"));
  }
  return text;
}

NodeConfig resolve_node_config(const NodeOptions& options) {
  NodeConfig config{options, given_run_id(options),  chosen_middleware(options), given_middleware_config(options),
                    {},      given_security(options)};
  config.middleware_config_file = names_a_config(config.middleware_config)
                                      ? named_config(config.middleware_config, config.middleware)
                                      : std::filesystem::path(config.middleware_config);
  return config;
}

std::optional<SecurityFiles> node_security(const NodeConfig& config, Role role, int id) {
  if (config.security.empty()) return std::nullopt;
  const std::string& given_role = config.options.security_role;
  return security_files(config.security, given_role.empty() ? security_role(role, id) : given_role);
}

std::vector<std::string> node_arguments(const NodeConfig& config, const std::filesystem::path& middleware_config) {
  const NodeOptions& o = config.options;
  std::vector<std::string> args{o.scenario.string(),
                                "--domain",
                                std::to_string(o.domain),
                                "--dds",
                                middleware_name(config.middleware),
                                "--dds-config",
                                middleware_config.string(),
                                "--clock",
                                clock_name(o.clock),
                                "--startup-timeout",
                                fmt::format("{}", o.startup_timeout),
                                "--step-timeout",
                                fmt::format("{}", o.step_timeout),
                                "--liveliness-lease",
                                fmt::format("{}", o.liveliness_lease)};
  if (o.duration) {
    args.push_back("--duration");
    args.push_back(fmt::format("{}", *o.duration));
  }
  if (o.seed) {
    args.push_back("--seed");
    args.push_back(fmt::format("{}", *o.seed));
  }
  if (!config.run_id.empty()) {
    args.push_back("--run-id");
    args.push_back(config.run_id);
  }
  if (!config.security.empty()) {
    args.push_back("--security");
    args.push_back(config.security.string());
  }
  if (o.rt_priority > 0) {
    args.push_back("--rt-priority");
    args.push_back(std::to_string(o.rt_priority));
  }
  return args;
}

Scenario load_node_scenario(const NodeOptions& options) {
  return load_scenario(options.scenario, options.duration, options.seed);
}

std::string process_origin() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return fmt::format("{}@{}", getpid(), host);
}

}  // namespace barsim::dds
