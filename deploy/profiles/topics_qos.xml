<?xml version="1.0" encoding="UTF-8"?>
<!--
  Data writer / data reader QoS of every USV topic, shared by all participant profiles
  (localhost.xml, multihost.xml, discovery_server.xml). usv::dds loads this file from the
  directory of the chosen participant profile when that file does not define these
  profiles itself; see docs/deploy.md.

  Three topic families:
    usv.state.*    usv/vessel_state, usv/target_state, usv/run_status, usv/planned_path,
                   usv/assignment, usv/fleet_assignment, usv/hunt_status, usv/fleet_state:
                   reliable, keep last 1, transient local
                   (a late joiner gets the last sample of every instance).
    usv.command.*  usv/vessel_command: reliable, keep last 1, volatile; deadline 200 ms and
                   MANUAL_BY_TOPIC liveliness with a 500 ms lease so that a dead agent is
                   noticed in well under a second. A command writer must write or assert
                   its liveliness at least every 500 ms, even while it waits.
    usv.map.*      usv/obstacle_map: reliable, transient local, one large sample (up to
                   4.3 MB by the IDL bounds) sent as fragments. Measured with Fast DDS 2.9.1:
                   SYNCHRONOUS publish mode fragments fine (the 1.x rule "large data needs
                   ASYNCHRONOUS" no longer holds): a 220 kB map of 2 x 250 polygons and a
                   4.3 MB map at the IDL bounds (2 x 512 polygons of 256 vertices) both
                   reached a reader that was already there and a late joiner, over SHM and
                   over UDP only, in < 0.5 s; ASYNCHRONOUS behaved the same. Memory policy
                   PREALLOCATED_WITH_REALLOC: for these bounded types Fast DDS preallocates
                   the full bound (4.3 MB) per allocated sample, hence allocated_samples 1;
                   the REALLOC part matters only if a type ever becomes unbounded.

    usv.report.*   usv/vessel_report: best effort, keep last 1, volatile. A measured boat's
                   position is worth something only while it is new: a lost report is
                   replaced by the next one (1..20 Hz), never retransmitted, and a slow or
                   distant reader never blocks the bridge. The reader requests best effort,
                   so a RELIABLE writer of another stack matches too. No deadline and
                   AUTOMATIC liveliness: the world judges a report's age by its content
                   (scenario external_vessels.stale_after_s / lost_after_s).

  Resource limits: the values below suit up to 64 vessels for tools that use these
  profiles directly; usv::dds overrides them in code from the fleet size (Fast DDS's own
  default of 10 instances silently drops the 11th vessel).

  Data sharing is OFF everywhere: delivery on one host goes through the SHM transport, the
  same path for every topic; it keeps /dev/shm use predictable.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>

    <!-- ===== state family ============================================================ -->
    <data_writer profile_name="usv.state.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <!-- Default is 3 s: a lost fragment would stall lock-step for seconds. -->
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="usv.state.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ===== command family ========================================================== -->
    <data_writer profile_name="usv.command.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <!-- Offered deadline: a writer promises a sample per instance at least this often. -->
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <!-- MANUAL_BY_TOPIC: only a write() or assert_liveliness() of this writer proves it
             alive, so a hung or killed agent is noticed after the lease. -->
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="usv.command.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <!-- Requested values must be no stricter than what writers offer, or they do not
             match: deadline >= 200 ms, MANUAL_BY_TOPIC, lease >= 500 ms. -->
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ===== obstacle map ============================================================ -->
    <data_writer profile_name="usv.map.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="usv.map.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ===== vessel reports (measured vessels) ======================================== -->
    <data_writer profile_name="usv.report.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="usv.report.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

  </profiles>
</dds>
