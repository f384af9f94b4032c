<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Fast DDS configuration for runs on one machine: the rules of
     config/cyclonedds-loopback.xml in Fast DDS's profile format. UDPv4 only
     (no shared-memory transport, no built-in transports), on 127.0.0.1
     only, no multicast (a metatraffic unicast locator replaces the default
     multicast one), and discovery by unicast to 127.0.0.1 over the
     participant indices Cyclone's MaxAutoParticipantIndex allows (0-120), so
     Fast DDS and Cyclone participants find each other. barsim sets the
     participant lease (leaseDuration, announced eight times per lease) from
     --liveliness-lease. Every barsim program on Fast DDS reads the
     participant profile "barsim" of this file unless given another with
     --dds-config / BARSIM_DDS_CONFIG. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>barsim_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>121</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="barsim">
      <rtps>
        <userTransports>
          <transport_id>barsim_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
