<?xml version="1.0" encoding="UTF-8"?>
<!-- The robot and the laptop on one network (Ethernet or Wi-Fi), discovering each other by
     unicast: Wi-Fi access points and many switches drop or rate-limit multicast.

     The addresses come from the environment; humanav_launch sets them from the manifest's
     `hosts` (robot -> HUMANAV_ROBOT_ADDRESS, laptop -> HUMANAV_LAPTOP_ADDRESS, the host a
     component runs on -> HUMANAV_SELF_ADDRESS). To run a component by hand, export the three
     yourself (docs/deployment.md shows how). A missing variable stops participant creation
     with a message naming it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- Pinned by address: the robot has Ethernet and Wi-Fi, and automatic selection
             could pick the wrong one. -->
        <NetworkInterface address="${HUMANAV_SELF_ADDRESS:?this host's address on the robot-laptop network (humanav_launch sets it from the manifest hosts)}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- A 640x480 rgb8 image is 921 600 B: 686 DDS fragments of 1344 B (FragmentSize, sized to
           fit an Ethernet MTU of 1500 with headers). MaxMessageSize packs ~10 fragments into one
           UDP datagram, which IP splits into ~10 packets: few system calls per image (the
           robot's CPU is small), but one lost packet loses 10 fragments, and under best effort
           one lost fragment loses the image. On a lossy Wi-Fi link set MaxMessageSize to
           1456B (one fragment per packet, no IP fragmentation), or lower the image rate. -->
      <MaxMessageSize>14720B</MaxMessageSize>
      <FragmentSize>1344B</FragmentSize>
    </General>
    <Discovery>
      <!-- Unicast discovery probes the ports of participant indices 0..Max at each peer:
           without `auto`, participants take random ports no peer can probe, and peers-only
           discovery fails. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Participants (processes) per host; each is one more port probed at every peer. -->
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <!-- Both hosts, this one too: without multicast, processes on one host find each
             other through their own address. -->
        <Peer Address="${HUMANAV_ROBOT_ADDRESS:?the robot's address (humanav_launch sets it from hosts.robot.address)}"/>
        <Peer Address="${HUMANAV_LAPTOP_ADDRESS:?the laptop's address (humanav_launch sets it from hosts.laptop.address)}"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- Room for a few images in flight (the default is ~200 kB, less than one image).
           `max` is requested and the kernel caps it at net.core.rmem_max / wmem_max (4 MiB
           on our machines; raise them with sysctl on a stock system). Never raise `min` above
           rmem_max: participant creation then fails. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <SocketSendBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
