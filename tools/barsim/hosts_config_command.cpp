// barsim dds-config: the middleware configuration of one host of a run
// spread over several machines (docs/deployment.md), its addresses checked;
// the text is each middleware's (runtime/transport/cyclone/host_config.cpp,
// runtime/transport/fastdds/host_config.cpp).
#include <arpa/inet.h>
#include <fmt/format.h>

#include <fstream>

#include "runtime/process/main_support.hpp"
#include "runtime/transport/middleware.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

/// Throws UsageError naming the option unless text is an IPv4 address in dotted form.
void check_ipv4(const std::string& text, const char* option) {
  in_addr parsed{};
  if (inet_pton(AF_INET, text.c_str(), &parsed) != 1) {
    throw dds::UsageError(fmt::format("{} {}: expected an IPv4 address such as 192.168.1.20", option, text));
  }
}

std::string hosts_config_text(const HostsConfigOptions& o) {
  check_ipv4(o.host.interface, "--interface");
  for (const std::string& p : o.host.peers) check_ipv4(p, "--peer");
  return dds::host_config(o.middleware, o.host);
}

}  // namespace

int hosts_config(const HostsConfigOptions& o) {
  const std::string text = hosts_config_text(o);
  if (o.out.empty()) {
    fmt::print("{}", text);
    return kExitOk;
  }
  std::ofstream out(o.out);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", o.out.string()));
  return kExitOk;
}

}  // namespace barsim::cli
