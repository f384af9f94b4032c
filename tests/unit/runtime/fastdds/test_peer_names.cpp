// Initial peers named in a Fast DDS configuration: resolved, or left out
// when the name does not resolve (yet), as Cyclone treats its <Peers>.
#include "runtime/transport/fastdds/peer_names.hpp"

#include <gtest/gtest.h>

#include <string>

#include "runtime/transport/fastdds/entities.hpp"
#include "runtime/transport/middleware.hpp"
#include "tests/unit/runtime/middleware_support.hpp"

namespace barsim::dds::fastdds {
namespace {

std::string peers(const std::string& locators) {
  return "<dds><profiles><participant profile_name=\"barsim\"><rtps><builtin><initialPeersList>" + locators +
         "</initialPeersList></builtin></rtps></participant></profiles></dds>";
}

std::string udpv4(const std::string& address) {
  return "<locator><udpv4><address>" + address + "</address></udpv4></locator>";
}

TEST(PeerNames, AddressesStayAsTheyAre) {
  const ResolvedPeers resolved = resolve_peer_names(peers(udpv4("127.0.0.1") + udpv4("10.1.2.3")));
  EXPECT_TRUE(resolved.skipped.empty());
  EXPECT_NE(resolved.config_xml.find("<address>127.0.0.1</address>"), std::string::npos) << resolved.config_xml;
  EXPECT_NE(resolved.config_xml.find("<address>10.1.2.3</address>"), std::string::npos) << resolved.config_xml;
}

TEST(PeerNames, ANameThatResolvesBecomesItsAddress) {
  const ResolvedPeers resolved = resolve_peer_names(peers(udpv4("localhost")));
  EXPECT_TRUE(resolved.skipped.empty());
  EXPECT_EQ(resolved.config_xml.find("localhost"), std::string::npos) << resolved.config_xml;
  EXPECT_NE(resolved.config_xml.find("<address>127."), std::string::npos) << resolved.config_xml;
}

TEST(PeerNames, ANameThatDoesNotResolveIsLeftOutAndNamed) {
  // ".invalid" never resolves (RFC 2606).
  const ResolvedPeers resolved =
      resolve_peer_names(peers(udpv4("plant.barsim.invalid") + udpv4("127.0.0.1") + udpv4("agent1.barsim.invalid")));
  EXPECT_EQ(resolved.skipped, (std::vector<std::string>{"plant.barsim.invalid", "agent1.barsim.invalid"}));
  EXPECT_EQ(resolved.config_xml.find("barsim.invalid"), std::string::npos) << resolved.config_xml;
  EXPECT_NE(resolved.config_xml.find("<address>127.0.0.1</address>"), std::string::npos) << resolved.config_xml;
  EXPECT_NE(resolved.config_xml.find("<initialPeersList>"), std::string::npos) << resolved.config_xml;
}

TEST(PeerNames, OnlyInitialPeersAreResolved) {
  // A name elsewhere (here a metatraffic locator) is Fast DDS's to judge.
  const std::string text =
      "<dds><profiles><participant profile_name=\"barsim\"><rtps><builtin><metatrafficUnicastLocatorList>" +
      udpv4("somewhere.barsim.invalid") +
      "</metatrafficUnicastLocatorList></builtin></rtps></participant></profiles></dds>";
  const ResolvedPeers resolved = resolve_peer_names(text);
  EXPECT_TRUE(resolved.skipped.empty());
  EXPECT_NE(resolved.config_xml.find("somewhere.barsim.invalid"), std::string::npos);
}

TEST(PeerNames, TextThatIsNotXmlIsRefused) { EXPECT_THROW(resolve_peer_names("<dds><profiles>"), FastddsError); }

TEST(PeerNames, AParticipantOpensAndTalksWithANameThatDoesNotResolveAmongItsPeers) {
  // Fast DDS alone refuses such a configuration ("DNS server did not return
  // any IPv4 address"): one container of a compose project that starts
  // before another would fail. Domain 223; one configuration per process.
  std::string config = test::loopback_config_text(Middleware::kFastdds);
  const std::string list = "<initialPeersList>";
  config.insert(config.find(list) + list.size(), udpv4("recorder.barsim.invalid"));
  auto from = open_participant({223, config, 1.0, Middleware::kFastdds, {}});
  auto to = open_participant({223, config, 1.0, Middleware::kFastdds, {}});
  from->join_run(run_partition("peer-names"));
  to->join_run(run_partition("peer-names"));
  std::vector<int> described;
  auto reader =
      to->create_reader(kVehicleTopic, {.wake = Wake::kBatch},
                        [&](const VehicleDescription& d, const SampleInfo&) { described.push_back(d.vehicle_id); });
  auto writer = from->create_writer(kVehicleTopic, 0.0);
  VehicleDescription d;
  d.vehicle_id = 2;
  writer->write(d);
  test::take_until(*reader, [&] { return !described.empty(); });
  EXPECT_EQ(described, std::vector<int>{2});
}

}  // namespace
}  // namespace barsim::dds::fastdds
