<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Fast DDS configuration for runs on one machine over shared
     memory (docs/runtime.md, "Shared memory"): config/fastdds-loopback.xml
     with Fast DDS's shared-memory transport beside its UDPv4 one, and data
     sharing. Participants of Fast DDS on this host send each other their
     data through shared memory (segments /dev/shm/fastrtps_*); discovery
     stays on UDPv4 at 127.0.0.1 (the metatraffic locators and initial
     peers of the loopback configuration), and so does every exchange with a
     participant that announces no shared-memory locator: a Cyclone DDS one,
     which runs on config/cyclonedds-shm.xml (the loopback rules), so that a
     mixed run works as on loopback. No default unicast locator is given: each
     transport adds its own (UDPv4 on 127.0.0.1, the whitelist; one
     shared-memory port). The data_writer and data_reader profiles "barsim"
     ask for data sharing: barsim gives it to the topics that can have it
     (unkeyed, bounded types with a bounded history: the plant's state, the
     time grant and the progress; docs/topics.md), whose writers then keep
     their samples in a pool their readers on this host read in place
     (/dev/shm/fast_datasharing_*); Fast DDS refuses it for the others,
     and for secure participants. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>barsim_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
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
          <transport_id>barsim_shm</transport_id>
          <transport_id>barsim_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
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
    <data_writer profile_name="barsim">
      <qos>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="barsim">
      <qos>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
