<?xml version="1.0" encoding="UTF-8"?>
<!-- rivermap in the field: the shore server and the boats on one IP network (a VPN over LTE / 5G, where
     multicast is usually not carried). Discovery is unicast to the shore server's address; boats find each
     other through it. Set RIVERMAP_SERVER_ADDRESS on the boats and RIVERMAP_DDS_INTERFACE everywhere.
     Secure: DDS Security with the identity in RIVERMAP_SECURITY_DIR (default /etc/rivermap/security), the
     folder deploy/pki/rivermap-pki enrols (docs/security.md). rivermap's programs check that folder at start
     (clock, expiry, revocation) and refuse to run this profile without one. -->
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
    <Security>
      <Authentication>
        <Library path="${RIVERMAP_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCertificate>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/identity.pem</IdentityCertificate>
        <IdentityCA>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/identity_ca.pem</IdentityCA>
        <PrivateKey>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/identity_key.pem</PrivateKey>
        <CRL>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/crl.pem</CRL>
      </Authentication>
      <AccessControl>
        <Library path="${RIVERMAP_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/governance.p7s</Governance>
        <Permissions>file:${RIVERMAP_SECURITY_DIR:-/etc/rivermap/security}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="${RIVERMAP_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
    <Internal>
      <!-- a scan of 60 KB over a lossy link: retransmit fragments quickly rather than whole samples -->
      <HeartbeatInterval>100ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
