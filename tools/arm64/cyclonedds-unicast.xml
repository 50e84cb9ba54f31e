<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for programs run under qemu-user (tools/arm64): loopback,
     unicast discovery only. qemu-user does not emulate IP_MULTICAST_IF. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
