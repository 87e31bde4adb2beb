<?xml version="1.0" encoding="UTF-8"?>
<!-- dtmpc's one-machine Cyclone DDS configuration (docs/ros2.md, "Loopback configuration").
     dtmpc uses it when CYCLONEDDS_URI is unset; give it to ROS 2 nodes on the same machine with
       export CYCLONEDDS_URI=file://$PWD/src/dds/cyclonedds-loopback.xml
     The loopback interface is not multicast-capable here, so discovery is unicast to localhost;
     MaxAutoParticipantIndex 32 lets up to 33 participants share a domain on the host. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="localhost"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
