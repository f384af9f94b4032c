// Initial peers named in a Fast DDS configuration, resolved the way Cyclone
// resolves its <Peers>: a name that does not resolve is skipped. Fast DDS 2.9
// refuses the whole configuration instead, and in a compose project a
// service's name resolves only once its container is up (docs/docker.md).
#pragma once

#include <string>
#include <vector>

namespace barsim::dds::fastdds {

struct ResolvedPeers {
  std::string config_xml;            ///< the configuration with every named initial peer an IPv4 address
  std::vector<std::string> skipped;  ///< names that did not resolve: their locators are left out
};

/// Replaces each <initialPeersList> locator's <udpv4><address> that is a
/// host name by its first IPv4 address, and leaves out the locators of names
/// that do not resolve. Throws FastddsError when the text is not XML.
ResolvedPeers resolve_peer_names(const std::string& config_xml);

}  // namespace barsim::dds::fastdds
