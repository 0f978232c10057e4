<?xml version="1.0" encoding="UTF-8"?>
<!--
  Test-only participant profile "usv.test.udp_only": like deploy/profiles/localhost.xml but
  without the SHM transport, so that large samples really travel as UDP fragments on
  127.0.0.1. Data profiles come from deploy/profiles/topics_qos.xml (DdsOptions::
  topics_qos_file).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>usv.test.udp_only</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="usv.test.udp_only">
      <rtps>
        <name>usv-test-udp-only</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>usv.test.udp_only</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
