// barsim dds-config: the Cyclone DDS configuration of one host of a run
// spread over several machines (docs/deployment.md): the host's own
// interface address, multicast off, and discovery by unicast to every peer
// host's address; the same settings as config/cyclonedds-loopback.xml
// otherwise.
#include <arpa/inet.h>
#include <fmt/format.h>

#include <fstream>

#include "runtime/main_support.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

/// An IPv4 address in dotted form, or UsageError naming the option.
std::string ipv4(const std::string& text, const char* option) {
  in_addr parsed{};
  if (inet_pton(AF_INET, text.c_str(), &parsed) != 1) {
    throw dds::UsageError(fmt::format("{} {}: expected an IPv4 address such as 192.168.1.20", option, text));
  }
  return text;
}

}  // namespace

std::string cyclone_hosts_config(const HostsConfigOptions& o) {
  std::string peers;
  for (const std::string& p : o.peers) peers += fmt::format("        <Peer address=\"{}\"/>\n", ipv4(p, "--peer"));
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Cyclone DDS configuration for the host {0} of a run across
     hosts (made by barsim dds-config; docs/deployment.md): it advertises
     and sends from {0} only, multicast is off, and it discovers the
     other hosts by unicast to their addresses. Cyclone 0.10 binds its
     unicast receive sockets to 0.0.0.0 all the same: fence the ports with a
     firewall if other networks reach this host (docs/deployment.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="{0}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>{1}</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="{0}"/>
{2}      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
)",
                     ipv4(o.interface, "--interface"), o.max_participant_index, peers);
}

int hosts_config(const HostsConfigOptions& o) {
  const std::string text = cyclone_hosts_config(o);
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
