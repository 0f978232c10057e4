<?xml version="1.0" encoding="UTF-8"?>
<!--
  localhost.xml without shared memory (UDPv4 on 127.0.0.1 only): the profile run.sh gives a
  coordinator it restarts, and the one to use for any process that replaces a killed one on
  a running host. Why: Fast DDS 2.9.1's SHM transport lets a new process take over the
  shared-memory port of the killed one, while the peers keep writing into the old port they
  have mapped, so the new process receives nothing over SHM (measured: 20 of 25 restarted
  readers got no sample; 0 of 25 with this profile; upstream eProsima/Fast-DDS PR 4728).
  Otherwise as localhost.xml: every socket binds 127.0.0.1 and no multicast group is joined:
    - no builtin transports; one UDPv4 transport whitelisted to 127.0.0.1;
    - discovery by unicast to 127.0.0.1 only; maxInitialPeersRange 64 so that the first 64
      participants of a domain on this host all probe each other (default 4: with 20
      processes only 4 found each other);
    - participant lease 1 s, announced every 250 ms: a dead process is dropped in ~1 s and a
      late joiner is found in ~0.15 s.
  The data writer/reader profiles are in topics_qos.xml next to this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>usv.localhost.udp</transport_id>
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
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>usv.localhost.udp</transport_id>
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
