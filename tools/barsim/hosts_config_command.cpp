// barsim dds-config: the middleware configuration of one host of a run
// spread over several machines (docs/deployment.md): the host's own
// interface address, multicast off, and discovery by unicast to every peer
// host's address; the same settings as config/cyclonedds-loopback.xml (or
// config/fastdds-loopback.xml with --dds fastdds) otherwise.
#include <arpa/inet.h>
#include <fmt/format.h>

#include <fstream>

#include "runtime/main_support.hpp"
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

std::string cyclone_config(const HostsConfigOptions& o) {
  std::string peers;
  for (const std::string& p : o.peers) peers += fmt::format("        <Peer address=\"{}\"/>\n", p);
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Cyclone DDS configuration for the host {0} of a run across
     hosts (made by barsim dds-config; docs/deployment.md): it advertises
     and sends from {0} only, multicast is off, and it discovers the
     other hosts by unicast to their addresses. Cyclone binds its unicast receive
     sockets to 0.0.0.0 all the same (its sending sockets to {0}): fence
     the ports with a firewall if other networks reach this host, or use
     Fast DDS (docs/deployment.md). -->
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
                     o.interface, o.max_participant_index, peers);
}

/// The locator of address in a Fast DDS profile, indented by `indent`.
std::string fastdds_locator(const std::string& address, int indent) {
  return fmt::format("{0:{1}}<locator><udpv4><address>{2}</address></udpv4></locator>\n", "", indent, address);
}

std::string fastdds_config(const HostsConfigOptions& o) {
  std::string peers = fastdds_locator(o.interface, 12);
  for (const std::string& p : o.peers) peers += fastdds_locator(p, 12);
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Fast DDS configuration for the host {0} of a run across
     hosts (made by barsim dds-config --dds fastdds; docs/deployment.md):
     UDPv4 on {0} only (every socket, sending and receiving, is bound to
     it), no multicast, discovery by unicast to the other hosts' addresses
     over participant indices 0 to {1}. The participant profile "barsim", as
     in config/fastdds-loopback.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>barsim_host</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>{0}</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>{2}</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="barsim">
      <rtps>
        <userTransports>
          <transport_id>barsim_host</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
{3}        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
{4}          </metatrafficUnicastLocatorList>
          <initialPeersList>
{5}          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)",
                     o.interface, o.max_participant_index, o.max_participant_index + 1,
                     fastdds_locator(o.interface, 10), fastdds_locator(o.interface, 12), peers);
}

}  // namespace

std::string hosts_config_text(const HostsConfigOptions& o) {
  check_ipv4(o.interface, "--interface");
  for (const std::string& p : o.peers) check_ipv4(p, "--peer");
  return o.middleware == dds::Middleware::kFastdds ? fastdds_config(o) : cyclone_config(o);
}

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
