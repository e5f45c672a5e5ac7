<?xml version="1.0" encoding="UTF-8" ?>
<!-- Default Fast DDS participant profile of the twin's processes: announce a new participant
     every 50 ms for its first 20 announcements (instead of 5 x 100 ms), so that a process that
     joins a running graph (recorder, controller) is discovered in well under a second
     (REFERENCE.md §5). ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_DOMAIN_ID still apply. -->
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
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
