<?xml version="1.0" encoding="UTF-8"?>
<!-- The endpoint QoS of every gyrocosim profile: the one source of the data and status
     topics' QoS. deploy/profiles/make-profiles.py copies it into local.xml, lan.xml,
     discovery-server.xml and secure.xml (which differ only in transport, discovery and
     security); tests/multihost/profiles_consistent.sh fails when one of them differs.
     Edit this file, then run deploy/profiles/make-profiles.py. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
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
