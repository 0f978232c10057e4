<?xml version="1.0" encoding="UTF-8"?>
<!--
  Participant profile "usv.participant" with DDS-Security (OMG DDS-Security 1.1 builtin
  plugins, Fast DDS 2.9): PKI-DH authentication, Access-Control-Permissions, AES-GCM-GMAC
  crypto. With the governance of deploy/pki.sh, discovery, liveliness, the RTPS messages and
  every topic's data are signed and encrypted, participants without a certificate of the
  fleet's identity CA are refused, and each identity may only read and write what its
  permissions grant (docs/security.md).
  Transports as localhost.xml: this host only, SHM + UDPv4 on 127.0.0.1, unicast discovery.
  (secure_udp.xml: the same without shared memory, so that everything crosses a socket.)
  The data writer/reader profiles are in topics_qos.xml next to this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>usv.secure.shm</transport_id>
        <type>SHM</type>
        <!-- 10 s, not 1 s: a stopped or starved process keeps its port (localhost.xml). -->
        <healthy_check_timeout_ms>10000</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>usv.secure.udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="usv.participant">
      <rtps>
        <name>usv</name>
        <propertiesPolicy>
          <properties>
            <!-- The DDS-Security builtin plugins. The files of each process's identity
                 (identity CA, certificate, key, permissions CA, governance, permissions)
                 are set by the program from its PKI folder and identity name
                 (usv::dds::pkiFiles; docs/security.md), not here. -->
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>usv.secure.shm</transport_id>
          <transport_id>usv.secure.udp</transport_id>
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
