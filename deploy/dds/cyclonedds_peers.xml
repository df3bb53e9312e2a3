<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS: a fixed peer list, no multicast (networks that block it);
     the counterpart of fastdds_peers.xml. List every host of the deployment
     (this one included) under Peers and name this host's interface. Edit the
     addresses: 192.0.2.x are placeholders from the documentation range
     (RFC 5737). With multicast blocked, AllowMulticast must be false
     (docs/DDS.md: left on, dds_delete() hung). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.10"/>
        <Peer address="192.0.2.11"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
