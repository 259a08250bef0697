<?xml version="1.0" encoding="UTF-8"?>
<!-- Everything on one machine over the loopback interface: tests, the demo, benchmarks.
     Isolate parallel runs with distinct domain ids (--domain / HUMANAV_DOMAIN). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- 640x480 images are ~15 UDP datagrams of 64 kB; a larger buffer keeps best-effort
           streams from losing fragments. Capped by net.core.rmem_max. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
