<?xml version="1.0" encoding="UTF-8" ?>
<!--
  TritonZ QoS profiles for a thin, lossy tether (or a WiFi buoy): the same topic classes as
  lan.xml, with the timing changed where loss hurt (measured in docs/tether.md).
  - UDP only: no shared-memory transport and no data sharing, so no boost interprocess mutex
    whose timed lock dies when the host's clock steps back, and every packet goes through the
    interface we measure.
  - Discovery needs no multicast: announcements also go to 127.0.0.1 (the other services of this
    host) and to every host in TRITONZ_PEERS (added in code, e.g. "192.168.2.2"). Multicast is
    still tried; where it works it only helps.
  - A participant is dropped after 10 s without an announcement (every 0.5 s): three lost in a
    row at 20 % loss no longer drop the topside with all its writers. A new participant
    announces itself 20 times in its first 2 s, so a fresh `tritonz arm` is found at once.
  - Reliable classes heartbeat faster and answer NACKs at once: a lost arm request is resent
    within about 50 ms.
  - Socket buffers of 4 MiB, sized for video bursts (the kernel caps them at net.core.rmem_max
    and wmem_max).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Every sample, also between endpoints of one process, goes through the transport: lan.xml
       says why (a Fast DDS 2.9 deadlock that froze tritonz-propulsion). -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tritonz_tether_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- Unicast announcements go to this many participants per host (ports of participant
             ids 0..19): the vehicle runs up to seven processes, the topside a few tools. -->
        <maxInitialPeersRange>20</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tritonz_participant">
      <rtps>
        <userTransports><transport_id>tritonz_tether_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>20</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <!-- Bring-up copies (services/common/include/tritonz/common/bring_up_copies.hpp): for 10 s
             after a participant starts, and after another one is first heard, datagrams up to
             16 KiB between them go three times (at most 256 KiB of copies each), so a DDS Security
             handshake and its token exchange do not wait on Fast DDS 2.9's fixed 1 s and 3 s
             repairs at 20 % loss. Video frames are larger and go once. -->
        <propertiesPolicy>
          <properties>
            <property><name>tritonz.bring_up.copies</name><value>3</value></property>
            <property><name>tritonz.bring_up.window_s</name><value>10</value></property>
            <property><name>tritonz.bring_up.budget_kb</name><value>256</value></property>
            <property><name>tritonz.bring_up.max_datagram</name><value>16384</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- command: pilot/command, manipulation/command. A stale command is worse than a lost one:
         best effort, only the newest; the strongest live source owns it. No lifespan: Fast DDS
         checks it against the sender's clock, so a topside clock 0.25 s behind the vehicle's
         dropped every command. Staleness is judged by arrival, on the vehicle's monotonic clock
         (propulsion's 0.5 s pilot timeout), and keep-last-1 never queues an old command. -->
    <data_writer profile_name="command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- request: propulsion/arm, mode changes. Must arrive, once, quickly; volatile so a
         restarted service never acts on an old arm request. -->
    <data_writer profile_name="request_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <initialHeartbeatDelay><sec>0</sec><nanosec>5000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="request_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- state: propulsion/status, sensing/leak. A late joiner sees the current value at once. -->
    <data_writer profile_name="state_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- health: over the tether a killed process is noticed in ~3 s (a 1 s lease is four lost
         announcements in a row, which 20 % loss gives several times in ten minutes);
         each service's instance also carries a deadline (published at 1 Hz), the backstop that
         names which process went quiet. -->
    <data_writer profile_name="health_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="health_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- telemetry: sensing/*, propulsion/thrusters, sim/ground_truth. Freshest wins. -->
    <data_writer profile_name="telemetry_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="telemetry_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- video: video/frame. Never starves control: asynchronous writer (a flow controller capping
         bytes/s is attached in code, from config: Fast DDS 2.9 cannot declare one in XML),
         only the newest frame, and one queued behind the budget for 500 ms is dropped: that
         lifespan is on the writer only, which checks it against its own clock; a reader's
         lifespan would compare the camera host's stamp with its own clock (see the command
         class). Receivers judge lateness against the delay floor they measure
         (ClockOffsetEstimator). -->
    <data_writer profile_name="video_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <lifespan><duration><sec>0</sec><nanosec>500000000</nanosec></duration></lifespan>
      </qos>
    </data_writer>
    <data_reader profile_name="video_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
