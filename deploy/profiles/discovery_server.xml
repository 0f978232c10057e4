<?xml version="1.0" encoding="UTF-8"?>
<!--
  Discovery through a Fast DDS discovery server instead of multicast: scales to many more
  processes (measured: 60 processes matched in ~12 s through a server, ~25 s with plain
  discovery) and works on networks without multicast.

  Two profiles:
    "usv.participant"       the clients (every USV process); they announce themselves only
                            to the server at 127.0.0.1:11811 and bind 127.0.0.1 / SHM.
    "usv.discovery_server"  the server, started before the clients with
                              fastdds discovery -x usv.discovery_server@deploy/profiles/discovery_server.xml
                            It binds only 127.0.0.1:11811 (without this profile the tool
                            binds 0.0.0.0 even when given -l 127.0.0.1).
  For several hosts, replace 127.0.0.1 by the server host's address in both profiles (and
  drop the interfaceWhiteList of the clients, or list their own addresses).
  The server GUID prefix below is the one Fast DDS tools use for server id 0; clients must
  name the same prefix.
  The data writer/reader profiles are in topics_qos.xml next to this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>usv.ds.client.shm</transport_id>
        <type>SHM</type>
        <!-- 10 s, not 1 s: a stopped or starved process keeps its port (localhost.xml). -->
        <healthy_check_timeout_ms>10000</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>usv.ds.client.udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>usv.ds.server.udp</transport_id>
        <type>UDPv4</type>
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
          <transport_id>usv.ds.client.shm</transport_id>
          <transport_id>usv.ds.client.udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="usv.discovery_server">
      <rtps>
        <name>usv-discovery-server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>usv.ds.server.udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
