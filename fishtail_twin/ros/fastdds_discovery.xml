<?xml version="1.0" encoding="UTF-8" ?>
<!-- Default Fast DDS participant profile of the twin's processes: a new participant announces
     itself every 50 ms for its first 20 announcements (instead of 5 x 100 ms), and every
     participant re-announces every 0.25 s (instead of 3 s), so that a process joining a running
     graph (recorder, controller) is discovered in well under a second instead of up to ~3 s
     (docs/toolchain.md §3). ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_DOMAIN_ID still apply.
     Reliable writers send a heartbeat every 50 ms (instead of 3 s) while samples are not yet
     acknowledged, so that a node that stops (fishtail_twin/ros/spin.py) learns within ~50 ms
     that its last messages reached every subscriber (a recorder); with 3 s, waiting for the
     acknowledgements at a stop took 0.7-3 s (measured between two processes here). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="fishtail_fast_discovery" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>20</count>
            <period>
              <sec>0</sec>
              <nanosec>50000000</nanosec>
            </period>
          </initialAnnouncements>
          <leaseAnnouncement>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
          </leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="fishtail_reliable_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>50000000</nanosec>
      </heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
