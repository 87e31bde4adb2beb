<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS on loopback without multicast (`lo` is not multicast-capable here), the counterpart
     of src/dds/cyclonedds-loopback.xml: one UDPv4 transport bound to 127.0.0.1 and no built-in
     transports (no shared memory, no multicast), unicast discovery to 127.0.0.1. Participant
     ports follow the RTPS mapping both vendors use (7400 + 250 domain + 10 + 2 index); the
     initial peers cover the indices Cyclone assigns up to its MaxAutoParticipantIndex of 32. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dtmpc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>33</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dtmpc_test_participant">
      <rtps>
        <name>dtmpc_fastdds_peer</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dtmpc_udp_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <!-- Announced every 0.2 s (the default is 3 s): a participant that joins after the
               first announcements, such as the short-lived dtmpc sim, learns this one within
               its life. -->
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>200000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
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
  </profiles>
</dds>
