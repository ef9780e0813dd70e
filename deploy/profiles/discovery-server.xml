<?xml version="1.0" encoding="UTF-8" ?>
<!--
  gyrocosim's Fast DDS profile "discovery-server": services on several hosts of a network
  without multicast (routed networks, VPNs, clouds, or simply a LAN where multicast is
  filtered). Every service is a client of a Fast DDS discovery server:

    server host:  GYROCOSIM_DISCOVERY_SERVER=10.0.0.5:11811 deploy/launch/discovery-server.sh
    each service: GYROCOSIM_PROFILE=discovery-server GYROCOSIM_DISCOVERY_SERVER=10.0.0.5:11811 \
                  deploy/launch/<service>.sh SCENARIO.yaml ...
  (the launch scripts also take both as options, see README.md, "Running on several hosts").

  How the server address gets in: deploy/launch/common.sh exports it as ROS_DISCOVERY_SERVER,
  the Fast DDS 2.9 variable that turns every participant whose discovery protocol is SIMPLE
  (as below) into a CLIENT of the servers it lists ("IP:PORT", several separated by ";", the
  n-th one being the server started with server id n). XML has no variables, and the
  address belongs to the deployment, not to this file. A service started without that
  variable would discover nobody and stop after cosim.peer_timeout naming the services it
  did not see; common.sh refuses to start it in the first place.

  Transport: UDPv4 only, unicast only. The clients send their announcements to the server,
  which tells each client where the others are; data then flows directly between the
  services (the server is not on the data path and not on the critical path). Shared
  memory is off, so that a service's traffic is the same whether its peer is on the same
  host or not (and nothing is left in /dev/shm by a killed service).

  The endpoint QoS (from "Data topics" on) is the same as in local.xml and lan.xml (keep
  them in step when you edit; tests/multihost checks it): the services refuse settings that
  break the lockstep protocol.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 on every interface. Restrict it with an interfaceWhiteList of this host's
           address on the co-simulation network if it has several. -->
      <transport_descriptor>
        <transport_id>gyrocosim_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="gyrocosim_participant">
      <rtps>
        <userTransports>
          <transport_id>gyrocosim_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- SIMPLE here; ROS_DISCOVERY_SERVER (set by common.sh) makes it a CLIENT. -->
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- A participant that vanishes without saying goodbye is dropped after 10 s;
                 peers are detected faster through the status writers' liveliness
                 (cosim.liveliness_timeout, set by the services). -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
          <!-- Discovery traffic on unicast only: a unicast metatraffic locator (any address
               of this host, the domain's well-known port) and no multicast one. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4/></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <!-- The discovery server's own participant (deploy/launch/discovery-server.sh passes
         "gyrocosim_discovery_server@<this file>" to the tool, whose listening address and port
         options replace the locator below). UDPv4 only, like the clients: the default transports of
         the tool would add shared memory. -->
    <participant profile_name="gyrocosim_discovery_server">
      <rtps>
        <userTransports>
          <transport_id>gyrocosim_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <!-- Data topics (vehicle, instruments, measurements, torques, records).
         RELIABLE + KEEP_ALL: a closed loop that must lose nothing; a sample is dropped from
         the writer only once every reader acknowledged it. The application's flow control
         keeps at most 576 samples in flight, so 4096 is a wide margin (a writer's unacked
         samples also include up to one heartbeat period of acknowledgements, see below).
         Resource limits are bounded and preallocated: memory cannot grow during a run.
         VOLATILE: no sample is written before every endpoint matched (start-up handshake).
         SYNCHRONOUS publish mode: write() hands the sample to the transport in the calling
         thread, no extra thread hop on the critical path.
         max_blocking_time 5 s: write() blocks only if the history is full, i.e. a reader
         stopped acknowledging; then it fails and the service stops with an error.
         Data sharing OFF: with shared memory already used as transport, it would add a
         /dev/shm segment per writer and block writers on slow readers' pools. -->
    <data_writer profile_name="gyrocosim_data_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>4096</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>5</sec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <!-- Acknowledgements free the writer's history: ask for them often (default 3 s). -->
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
        <!-- Ignore NACKs for a sample sent less than 1 ms ago (default 0). Fast DDS 2.9.1
             arms this timer for each reader at every send unless it is already armed:
             with 0 it expired at once, and every sample woke the participant's event
             thread, which then fought the sending thread for the writer's lock (a third
             of the plant's futex calls). A lost sample is still repaired, at worst at the
             next heartbeat. Measured: README, Performance. -->
        <nackSupressionDuration><sec>0</sec><nanosec>1000000</nanosec></nackSupressionDuration>
      </times>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="gyrocosim_data_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
          <allocated_samples>4096</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- Status topic (start-up handshake, the logger's progress, end of run, faults).
         RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1 per writer: each service's current state,
         also delivered to a service that starts later. The readers keep the last 64 samples
         of all writers together. Liveliness is set by the services, not here:
         MANUAL_BY_TOPIC with the lease cosim.liveliness_timeout, asserted by each service's
         main thread, so that a killed, stopped or hung service is detected by the others. -->
    <data_writer profile_name="gyrocosim_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <data_reader profile_name="gyrocosim_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
