<?xml version="1.0" encoding="UTF-8"?>
<!--
  Participant profile "usv.participant" for processes that all run on this host (the
  default). Every socket binds 127.0.0.1 and no multicast group is joined:
    - no builtin transports; one SHM transport and one UDPv4 transport whitelisted to
      127.0.0.1 (SHM carries the data between local processes, UDP the rest);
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
        <transport_id>usv.localhost.shm</transport_id>
        <type>SHM</type>
        <!-- Fast DDS's default is 1000 ms: a listener that has not woken for that long (a
             process stopped 3 s by SIGSTOP, or starved) gets its port marked dead, and the
             writers and the listener then recreate the port, each on its own: measured, the
             segment was recreated in every 3 s stop. 10 s: stops shorter than ~6 s touch
             nothing (docs/deploy.md, "Shared memory"). -->
        <healthy_check_timeout_ms>10000</healthy_check_timeout_ms>
      </transport_descriptor>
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
          <transport_id>usv.localhost.shm</transport_id>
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
