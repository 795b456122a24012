<?xml version="1.0" encoding="UTF-8" ?>
<!--
  TritonZ QoS profiles for a wired LAN (topside laptop and the Pi on one Ethernet segment).
  Every process loads this file; each topic class of DESIGN.md section 2 is a pair of profiles
  "<class>_writer" / "<class>_reader". Vehicle partitions and ownership strengths are set in code,
  from the command line and config, because they differ per process.
  - UDP only, even between processes of one host: no shared-memory transport, no data sharing.
    With Fast DDS 2.9's shared memory, a process killed outright (kill -9, a crash) while its
    listener was not waiting leaves its port looking healthy to every process that had sent to
    it; the next process to take that participant id opens a new port, and the old processes
    keep writing into the dead one, so they never reach it (found in CI after a kill -9 of a
    pilot tool: every later `tritonz` command went unanswered; reproduced about once in 60 kills
    under load). Over UDP the kernel owns the port and a new process simply receives.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Every sample, also between endpoints of one process, goes through the transport. Fast DDS
       2.9 delivers a write to a reader of the same process inside the write, and that reader's
       liveliness bookkeeping then locks every reader of the participant; a write made while a
       listener thread holds its reader's lock and waits for the writer's thread deadlocks the
       process (tritonz-propulsion froze this way, every thread waiting, after an arm while pilot
       commands arrived: in 5 of 13 tether-test runs of 1.5-5 min). Our services write and read
       their own health (the duplicate check), so this is on the common path; what it costs is a
       loopback datagram for those few samples. -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tritonz_lan_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tritonz_participant">
      <rtps>
        <userTransports><transport_id>tritonz_lan_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A vanished host is dropped after 3 s; services also carry their own 1 s liveliness. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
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
        <initialHeartbeatDelay><sec>0</sec><nanosec>10000000</nanosec></initialHeartbeatDelay>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="request_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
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
        <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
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

    <!-- health: system/health is state plus liveliness, so a killed process is noticed in ~1 s;
         each service's instance also carries a deadline (published at 1 Hz), the backstop that
         names which process went quiet. -->
    <data_writer profile_name="health_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <!-- The log line "RTPS_WRITER Error ... Error when restarting liveliness timer" (seen in
         propulsion's log around arming) comes from this reader's finite lease, the only lease on
         a reliable reader here. Reading Fast DDS 2.9.1 (src/cpp/rtps/writer/LivelinessManager.cpp):
         a reliable reader asserts a remote writer's liveliness as each sample arrives
         (StatefulReader::assert_writer_liveliness); if that writer's lease timer fires at the same
         moment, timer_expired() marks it not alive without looking at the time just renewed, and
         the assertion then finds no live writer and logs the error. A writer whose liveliness
         messages arrive late by a lease (a process just started or stalling under load, a short-lived
         CLI) makes the two coincide. The cost is one spurious not-alive / alive pair on
         system/health for that writer; nothing in the control path uses liveliness (pilot input
         is judged by its arrival), and the next sample or liveliness message revives it. Not
         reproduced on purpose (a dozen arm/disarm cycles with a pilot stream: no such line). -->
    <data_reader profile_name="health_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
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
