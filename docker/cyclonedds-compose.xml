<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration of the containers of docker/compose.yaml (docs/ros2.md, "Docker"):
     each container has its own address on the compose network, which carries multicast, so
     discovery is Cyclone's and ROS 2's default (SPDP multicast) on the container's interface.
     A ROS 2 container with rmw_cyclonedds_cpp and no CYCLONEDDS_URI finds the others the same
     way. MaxAutoParticipantIndex 32 as in src/dds/cyclonedds-loopback.xml. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
