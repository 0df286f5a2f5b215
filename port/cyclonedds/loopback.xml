<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for eta's tests and examples: loopback only. Interface lo, no multicast,
     discovery by unicast to 127.0.0.1, so no traffic leaves the machine.
     Use: CYCLONEDDS_URI=file://<absolute path of this file> (eta_team sets it when unset). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="lo" multicast="false"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <Transport>udp</Transport>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
