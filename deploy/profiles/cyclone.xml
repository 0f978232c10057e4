<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10 configuration for a Cyclone participant (a bridge, a tool) joining a
  run on this host that uses our default Fast DDS profile, localhost.xml (docs/cyclone.md).
    - Interface: the loopback interface only (127.0.0.1); no other interface is used.
      Cyclone still binds its UDP sockets to 0.0.0.0 (measured, docs/cyclone.md): traffic
      goes to 127.0.0.1 only, but the ports are open on every address of the host.
    - AllowMulticast false: localhost.xml joins no multicast group, so multicast discovery
      would reach none of our processes; discovery is unicast to the peer 127.0.0.1.
    - ParticipantIndex auto: Cyclone takes the first free participant index and its ports
      (7400 + 250 domain + 10 + 2 index), which is where Fast DDS's unicast discovery
      (maxInitialPeersRange 64 in localhost.xml: indices 0..63) looks for it, and probes
      the ports of indices 0..MaxAutoParticipantIndex at 127.0.0.1 for peers.
    - MaxAutoParticipantIndex 63: Cyclone's default (9) allows 10 participants per host;
      a Cyclone bridge joining a run with 10 participants already running (world,
      coordinator, recorder and 7 agents: one vessel of an 8-vessel fleet on the bridge)
      fails with "Failed to find a free participant index". 63 matches the 64 indices Fast
      DDS probes (tests/system/cyclone_participant_index.sh).
  Use: usv_cyclone_bridge / usv_cyclone_reader load this file by default (--config FILE
  for another); other Cyclone programs: CYCLONEDDS_URI=file://$PWD/deploy/profiles/cyclone.xml
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
