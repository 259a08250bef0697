<?xml version="1.0" encoding="UTF-8"?>
<!-- Everything on one machine, with large samples between processes through shared memory
     (iceoryx) instead of loopback UDP: an image is handed over, not copied through the kernel.

     Needs a running RouDi (iox-roudi, Debian package iceoryx) for the same user: without it
     participant creation waits forever. A manifest with `shared_memory: {start_roudi: true}`
     has humanav_launch start it with deploy/iceoryx/roudi.toml before the components and stop
     it after them; otherwise start it yourself (docs/deployment.md).

     Cyclone uses shared memory between processes of one host when the QoS allows it (keep
     last, volatile or transient local: all of our profiles) and UDP otherwise and to other
     hosts. To add shared memory to the robot of a robot-laptop deployment, copy the
     SharedMemory element into a copy of robot_laptop.xml. -->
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
    <SharedMemory>
      <Enable>true</Enable>
      <!-- iceoryx's own messages at info are one per endpoint; warnings are what matters. -->
      <LogLevel>warn</LogLevel>
    </SharedMemory>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
