#include "tools/barsim/run_children.hpp"

#include <signal.h>

#include <fmt/format.h>

#include <cstring>
#include <optional>

#include "runtime/process/main_support.hpp"
#include "runtime/process/node.hpp"

namespace barsim::cli {
namespace {

struct ChildSpec {
  std::string name;
  std::string role;  ///< as --dds-for names it
  std::string program;
  std::string log;
  std::vector<std::string> extra;
};

/// Each child's middleware: --dds, or --dds-for ROLE=IMPL. Throws UsageError
/// for an entry that names no role or no middleware.
std::map<std::string, dds::Middleware> middlewares_for(const RunOptions& o, dds::Middleware by_default,
                                                       const std::vector<ChildSpec>& specs) {
  std::map<std::string, dds::Middleware> chosen;
  for (const ChildSpec& spec : specs) chosen[spec.role] = by_default;
  for (const std::string& entry : o.middleware_for) {
    const auto equals = entry.find('=');
    const std::string role = entry.substr(0, equals);
    const auto middleware =
        equals == std::string::npos ? std::nullopt : dds::middleware_named(entry.substr(equals + 1));
    if (!chosen.contains(role) || !middleware) {
      throw dds::UsageError(fmt::format(
          "--dds-for {}: expected ROLE=IMPL, ROLE one of plant, agent1, agent2, supervisor, recorder and IMPL cyclone "
          "or fastdds",
          entry));
    }
    chosen[role] = *middleware;
  }
  return chosen;
}

}  // namespace

RunChildren start_children(const RunOptions& o, const dds::NodeConfig& node) {
  const std::vector<ChildSpec> specs{
      {std::string(kRecorder), "recorder", "barsim-recorder", "recorder.log", {"--out", o.out.string()}},
      {"plant", "plant", "barsim-plant", "plant.log", {}},
      {"agent 1", "agent1", "barsim-uav-agent", "agent-1.log", {"--vehicle", "1"}},
      {"agent 2", "agent2", "barsim-uav-agent", "agent-2.log", {"--vehicle", "2"}},
      {"supervisor", "supervisor", "barsim-supervisor", "supervisor.log", {}},
  };
  const std::map<std::string, dds::Middleware> middlewares = middlewares_for(o, node.middleware, specs);
  RunChildren out;
  for (const ChildSpec& spec : specs) {
    if (o.external_agent && spec.name == fmt::format("agent {}", *o.external_agent)) continue;
    // A configuration's name gives every child that configuration of its
    // middleware. A file is one middleware's: a child on the other gets that
    // middleware's loopback configuration.
    dds::NodeConfig child = node;
    child.middleware = middlewares.at(spec.role);
    if (spec.role != "plant" && !spec.role.starts_with("agent")) child.options.rt_priority = 0;  // the step's only
    const bool own = child.middleware == node.middleware;
    const std::string& given = node.middleware_config;
    const std::filesystem::path child_config =
        own ? node.middleware_config_file
            : dds::named_config(dds::names_a_config(given) ? given : "loopback", child.middleware);
    out.middleware_of[spec.name] = dds::middleware_name(child.middleware);
    std::vector<std::string> argv{sibling_program(spec.program).string()};
    for (const std::string& a : dds::node_arguments(child, child_config)) argv.push_back(a);
    argv.insert(argv.end(), spec.extra.begin(), spec.extra.end());
    out.owned.push_back(std::make_unique<ChildProcess>(spec.name, argv, o.out / "logs" / spec.log));
    out.all.push_back(out.owned.back().get());
  }
  return out;
}

std::string died(const ChildProcess& child, std::int64_t step) {
  const std::string origin = dds::process_origin();
  const int signo = *child.killed_by();
  const char* abbreviation = sigabbrev_np(signo);
  return fmt::format("{} ({}@{}) died{}: killed by signal {} (SIG{})", child.name(), child.pid(),
                     origin.substr(origin.find('@') + 1), step > 0 ? fmt::format(" at step {}", step) : "", signo,
                     abbreviation != nullptr ? abbreviation : "?");
}

void stop_the_run(std::vector<ChildProcess*>& children,
                  const std::function<void(const std::string&, const std::string&)>& sink) {
  std::vector<ChildProcess*> recorder, others;
  for (ChildProcess* c : children) (c->name() == kRecorder ? recorder : others).push_back(c);
  stop_children(others, 10.0);
  for (ChildProcess* c : others) c->drain(sink);
  if (!wait_for_children(recorder, 5.0)) stop_children(recorder, 10.0);
  for (ChildProcess* c : recorder) c->drain(sink);
}

}  // namespace barsim::cli
