<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Cyclone DDS configuration for runs on one machine: every
     participant uses the interface 127.0.0.1 only (it advertises and sends
     from 127.0.0.1; Cyclone 0.10 still binds its unicast receive sockets to
     0.0.0.0, docs/runtime.md), multicast is off and discovery is by
     unicast to the participant indices on 127.0.0.1. Every barsim program,
     test and benchmark uses this file unless given another with
     --dds-config / BARSIM_DDS_CONFIG (multi-host deployments, docker). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
