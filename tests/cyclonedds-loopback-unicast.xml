<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for the tests under qemu-user (RT_EMULATOR set: tools/arm64/run.sh):
     tests/cyclonedds-loopback.xml without multicast, whose IP_MULTICAST_IF
     qemu-user does not emulate; discovery by unicast to 127.0.0.1. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
