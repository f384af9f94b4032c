<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Fast DDS configuration for a docker-compose network
     (docker/docker-compose.yml): the twin of config/cyclonedds-compose.xml.
     Each service is its own host on the project's bridge network; discovery
     is by unicast to the services' names (compose's DNS resolves them), over
     participant indices 0-9 as Cyclone's MaxAutoParticipantIndex there;
     multicast is off (a metatraffic unicast locator on every interface
     replaces the default multicast one), and UDPv4 is the only transport
     (containers share no memory). A service lists every other one: barsim
     leaves out a name that does not resolve yet (its container is not up;
     Fast DDS alone would refuse the whole file), and the later container
     finds the earlier ones, so any start order discovers every pair. barsim
     sets the participant lease from --liveliness-lease, as on loopback. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>barsim_compose</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>10</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="barsim">
      <rtps>
        <userTransports>
          <transport_id>barsim_compose</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>0.0.0.0</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>plant</address></udpv4></locator>
            <locator><udpv4><address>agent1</address></udpv4></locator>
            <locator><udpv4><address>agent2</address></udpv4></locator>
            <locator><udpv4><address>supervisor</address></udpv4></locator>
            <locator><udpv4><address>recorder</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
