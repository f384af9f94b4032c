// The Cyclone DDS configuration of one host of a run across hosts
// (barsim dds-config; docs/deployment.md).
#include <fmt/format.h>

#include "runtime/transport/middlewares.hpp"

namespace barsim::dds::cyclone {

std::string host_config(const HostConfig& o) {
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
    <Internal>
      <!-- acknowledgements asked for every 20 ms (docs/performance.md) -->
      <HeartbeatInterval>20 ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
)",
                     o.interface, o.max_participant_index, peers);
}

}  // namespace barsim::dds::cyclone
