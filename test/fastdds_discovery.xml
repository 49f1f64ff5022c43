<?xml version="1.0" encoding="UTF-8" ?>
<!-- The test run's Fast DDS participant profile (test/ros_domain.py isolate() points FASTRTPS_DEFAULT_PROFILES_FILE
     here unless the environment names a profile file already). One change from Fast DDS's defaults: a participant
     re-announces itself every 0.5 s instead of every 3 s. With ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST two
     processes found each other only at the older participant's next periodic announcement, 0 to 3 s after the
     newer one started (measured: a probe saw an installed wave_source's first message 1.4-2.6 s after its spin
     marker, 0.1-0.3 s with this profile), and that wait, not the node, was most of each multi-process test.
     Everything else, the topics' QoS included, is what rmw_fastrtps sets without a profile. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="rollyaw_ros_tests" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
