<?xml version="1.0" encoding="utf-8"?>
<!--
  Cyclone DDS on the roadside node, for a traffic centre on another network
  (no multicast between them): discovery by unicast to configured peers.
  Install as /etc/roadside-tracker/cyclonedds.xml and point the service at it
  (README, "A traffic centre across networks"):
    systemctl edit roadside-tracker   ->  [Service]
                                          Environment=CYCLONEDDS_URI=file:///etc/roadside-tracker/cyclonedds.xml
  Addresses below are documentation examples (RFC 5737): replace them.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <!-- The interface towards the traffic centre (address or name, e.g. eth1). -->
      <Interfaces>
        <NetworkInterface address="192.0.2.10"/>
      </Interfaces>
      <!-- No multicast across the WAN; unicast discovery to the peers below. -->
      <AllowMulticast>false</AllowMulticast>
      <!-- Behind NAT: the public address the traffic centre reaches us at. -->
      <!-- <ExternalNetworkAddress>203.0.113.10</ExternalNetworkAddress> -->
    </General>
    <Discovery>
      <!-- A fixed index gives fixed ports, so the firewall can be exact:
           domain d, index i: discovery 7400 + 250 d + 10 + 2 i, data 7400 + 250 d + 11 + 2 i
           (domain 0, index 0: UDP 7410 and 7411). -->
      <ParticipantIndex>0</ParticipantIndex>
      <Peers>
        <!-- The traffic centre's subscriber host(s). -->
        <Peer address="198.51.100.20"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
