<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS: the library's defaults made explicit — one interface
     chosen automatically, multicast discovery; the counterpart of
     fastdds_default.xml (Cyclone has no shared-memory transport without
     iceoryx). For hosts on one LAN where multicast works. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>none</ParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
