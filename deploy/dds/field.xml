<?xml version="1.0" encoding="UTF-8"?>
<!-- rivermap in the field: the shore server and the boats on one IP network (a VPN over LTE / 5G, where
     multicast is usually not carried). Discovery is unicast to the shore server's address; boats find each
     other through it. Set RIVERMAP_SERVER_ADDRESS on the boats and RIVERMAP_DDS_INTERFACE everywhere. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="${RIVERMAP_DDS_INTERFACE:-eth0}"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers><Peer address="${RIVERMAP_SERVER_ADDRESS:-localhost}"/></Peers>
      <Tag>${RIVERMAP_DDS_TAG:-rivermap-field}</Tag>
    </Discovery>
    <Internal>
      <!-- a scan of 60 KB over a lossy link: retransmit fragments quickly rather than whole samples -->
      <HeartbeatInterval>100ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
