<?xml version="1.0" encoding="UTF-8"?>
<!-- rivermap on one machine (tests, the simulated fleet): loopback only, no multicast, unicast discovery on
     127.0.0.1. RIVERMAP_DDS_TAG separates concurrent runs: only participants with the same tag see each
     other. Environment references are expanded by rivermap (shared/dds/dds_profile.hpp). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
      <Tag>${RIVERMAP_DDS_TAG:-rivermap-loopback}</Tag>
    </Discovery>
  </Domain>
</CycloneDDS>
