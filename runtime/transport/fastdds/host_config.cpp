// The Fast DDS configuration of one host of a run across hosts
// (barsim dds-config --dds fastdds; docs/deployment.md).
#include <fmt/format.h>

#include "runtime/transport/middlewares.hpp"

namespace barsim::dds::fastdds {
namespace {

/// The locator of address in a Fast DDS profile, indented by `indent`.
std::string locator(const std::string& address, int indent) {
  return fmt::format("{0:{1}}<locator><udpv4><address>{2}</address></udpv4></locator>\n", "", indent, address);
}

}  // namespace

std::string host_config(const HostConfig& o) {
  std::string peers = locator(o.interface, 12);
  for (const std::string& p : o.peers) peers += locator(p, 12);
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
                     o.interface, o.max_participant_index, o.max_participant_index + 1, locator(o.interface, 10),
                     locator(o.interface, 12), peers);
}

}  // namespace barsim::dds::fastdds
