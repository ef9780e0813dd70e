<?xml version="1.0" encoding="UTF-8" ?>
<!--
  gyrocosim's Fast DDS profile "secure": local.xml (one host: shared memory and UDP on
  loopback) with DDS Security on: PKI-DH authentication, access control by signed
  permissions, AES-GCM-GMAC encryption. Selected with GYROCOSIM_PROFILE=secure (one host) or
  lan+secure (several hosts), and GYROCOSIM_SECURITY_DIR=DIR, the directory made by
  deploy/security/make-certs.sh DIR; each service then proves that it is DIR/<service>/cert.pem.
  (Not with the discovery server: Fast DDS 2.9 cannot secure one.) What this protects
  against and what it costs: README.md, "Security".

  The endpoint QoS (from "Data topics" on) is the same as in local.xml (keep them in step
  when you edit; tests/multihost checks it): the services refuse settings that break the
  lockstep protocol. Security changes no QoS: it encrypts and signs what the same QoS sends.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Shared memory between processes on this host: the fastest path. -->
      <transport_descriptor>
        <transport_id>gyrocosim_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <!-- UDPv4 restricted to the loopback interface: a fallback on the same host (and what
           discovery uses where shared memory is not available); nothing leaves the host. -->
      <transport_descriptor>
        <transport_id>gyrocosim_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="gyrocosim_participant">
      <rtps>
        <!-- DDS Security: the builtin plugins. The @...@ placeholders are file:// URIs that
             deploy/launch/common.sh fills in for each service from GYROCOSIM_SECURITY_DIR
             (deploy/security/make-certs.sh makes them): this profile is not loaded as it
             is. "lan+secure" puts this same block into the participant of lan.xml. -->
        <propertiesPolicy>
          <properties>
            <!-- Authentication: a peer must show a certificate of the identity CA and prove
                 that it holds its key (PKI-DH handshake); then a shared secret is agreed. -->
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>@IDENTITY_CA@</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>@CERTIFICATE@</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>@PRIVATE_KEY@</value>
            </property>
            <!-- Access control: the governance (what is protected) and the permissions (who
                 may publish or subscribe what), both signed by the permissions CA. -->
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>@PERMISSIONS_CA@</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>@GOVERNANCE@</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>@PERMISSIONS@</value>
            </property>
            <!-- Cryptography: AES-GCM encryption and GMAC signatures, as the governance asks. -->
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
        <userTransports>
          <transport_id>gyrocosim_shm</transport_id>
          <transport_id>gyrocosim_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A participant that vanishes without saying goodbye is dropped after 10 s;
                 peers are detected faster through the status writers' liveliness
                 (cosim.liveliness_timeout, set by the services). -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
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
