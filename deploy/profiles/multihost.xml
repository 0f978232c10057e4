<?xml version="1.0" encoding="UTF-8"?>
<!--
  Participant profile "usv.participant" for processes spread over several hosts on one
  network (e.g. the simulator on a laptop and a bridge on each boat's computer).
    - SHM between processes on the same host, UDPv4 on every interface of the host
      (whitelist an address below to keep DDS on one network card);
    - default DDS discovery: multicast announcements to 239.255.0.1, port 7400 + 250 x domain.
      Every host must be on the same domain id and the network must pass multicast; if it
      does not (many Wi-Fi access points, VPNs), use discovery_server.xml instead;
    - participant lease 3 s announced every 1 s: tolerant of a radio link dropping a few
      packets; a dead agent is still noticed in < 1 s through the command liveliness
      (topics_qos.xml), which does not depend on this lease.
  The data writer/reader profiles are in topics_qos.xml next to this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>usv.multihost.shm</transport_id>
        <type>SHM</type>
        <!-- 10 s, not 1 s: a stopped or starved process keeps its port (localhost.xml). -->
        <healthy_check_timeout_ms>10000</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>usv.multihost.udp</transport_id>
        <type>UDPv4</type>
        <!-- To use only one network card, list its address (and keep 127.0.0.1 if local
             tools must still connect):
        <interfaceWhiteList>
          <address>192.168.1.10</address>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        -->
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="usv.participant">
      <rtps>
        <name>usv</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>usv.multihost.shm</transport_id>
          <transport_id>usv.multihost.udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>1</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
