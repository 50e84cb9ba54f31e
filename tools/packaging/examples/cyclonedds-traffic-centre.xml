<?xml version="1.0" encoding="utf-8"?>
<!--
  Cyclone DDS for a subscriber at the traffic centre (roadside-echo, or any DDS
  application using idl/roadside.idl): unicast discovery of the roadside nodes.
    CYCLONEDDS_URI=file:///path/to/cyclonedds-traffic-centre.xml roadside-echo
  One <Peer> per roadside node. Addresses are documentation examples (RFC 5737).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="198.51.100.20"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- auto: the first free index from 0, so several subscribers can share the
           host; the nodes' firewalls then allow 7410-7430 (indices 0-9). -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.10"/>
        <!-- <Peer address="192.0.2.11"/>  another node -->
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
