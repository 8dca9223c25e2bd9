<?xml version="1.0" encoding="UTF-8" ?>
<!-- Probe candidate: the shipped participant with Fast DDS's default discovery timing (lease 20 s,
     announcements every 3 s, 5 initial announcements 100 ms apart). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>probe_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="flip_participant">
      <rtps>
        <name>flip</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>probe_udp</transport_id>
        </userTransports>
        <port>
          <domainIDGain>500</domainIDGain>
        </port>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>20</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>3</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
