<?xml version="1.0" encoding="UTF-8"?>
<!-- barsim's Cyclone DDS configuration named "shm" (docs/runtime.md,
     "Shared memory"): the rules of config/cyclonedds-loopback.xml, UDP on
     127.0.0.1 only. Under --dds-config shm the Fast DDS processes of a run
     share memory (config/fastdds-shm.xml) and the Cyclone ones stay on the
     loopback's UDP, which the Fast DDS ones also keep for them: a mixed run
     works as on loopback. Cyclone's own shared memory (iceoryx) needs a
     RouDi daemon running and carries only keep-last, volatile topics of
     fixed-size types; it is measured by bench/dds_benchmark.py --iceoryx,
     not configured here. -->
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
