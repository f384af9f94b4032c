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
    <Internal>
      <!-- Writers that await acknowledgements ask for them every 20 ms instead
           of 100: a status, a grant or a recording batch written alone is
           confirmed about 100 ms sooner (a one-step run: 0.41 s -> 0.28 s),
           and a lockstep run, whose writes carry their own, does not change
           (docs/performance.md, "Start-up and shut-down"). -->
      <HeartbeatInterval>20 ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
