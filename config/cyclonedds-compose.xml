<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Cyclone DDS configuration for a docker-compose network
     (docker/docker-compose.yml): each service is its own host on the
     project's bridge network. Discovery is by unicast to the other services'
     names, which compose's DNS resolves; multicast is off, because many
     container networks (overlay networks, podman's, most cloud ones) drop it.
     A service lists every other one: a name that does not resolve yet (its
     container is not up) is skipped with a warning, and the later container
     finds the earlier ones, so any start order discovers every pair. Each
     container holds one participant, so participant indices stay low. On a
     plain Docker bridge, multicast discovery works too: set AllowMulticast to
     true and drop the Peers (docs/docker.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="plant"/>
        <Peer address="agent1"/>
        <Peer address="agent2"/>
        <Peer address="supervisor"/>
        <Peer address="recorder"/>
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
