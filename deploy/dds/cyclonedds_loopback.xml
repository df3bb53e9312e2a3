<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS: every participant on this host, over 127.0.0.1 only; the
     counterpart of fastdds_loopback.xml, and it discovers Fast DDS
     participants that use that profile (and they it).
     `lo` has no MULTICAST flag here: discovery goes to the peer 127.0.0.1,
     at the unicast ports of participant indexes 0..32 (Fast DDS's
     maxInitialPeersRange 32 covers the same range), so each participant
     takes a free index (ParticipantIndex auto).
     Used by the integration tests and `deploy/demo.sh` with cyclonedds. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
