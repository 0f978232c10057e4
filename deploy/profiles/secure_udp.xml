<?xml version="1.0" encoding="UTF-8"?>
<!--
  Participant profile "usv.participant" with DDS-Security (OMG DDS-Security 1.1 builtin
  plugins, Fast DDS 2.9): PKI-DH authentication, Access-Control-Permissions, AES-GCM-GMAC
  crypto. With the governance of deploy/pki.sh, discovery, liveliness, the RTPS messages and
  every topic's data are signed and encrypted, participants without a certificate of the
  fleet's identity CA are refused, and each identity may only read and write what its
  permissions grant (docs/security.md).
  secure.xml without shared memory: UDPv4 only, so that every byte crosses a socket (the
  encryption capture test, or hosts that must not share /dev/shm). 127.0.0.1 only, unicast
  discovery; for two hosts replace 127.0.0.1 by this host's address in the whitelist and the
  metatraffic locator, and list the peers' addresses in initialPeersList.
  The data writer/reader profiles are in topics_qos.xml next to this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>usv.secure_udp.udp</transport_id>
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
          <transport_id>usv.secure_udp.udp</transport_id>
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
