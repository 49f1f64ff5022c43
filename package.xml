<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rollyaw_ros</name>
  <version>0.1.0</version>
  <description>
    Online coupled roll-yaw response of a ship in beam waves: RAO from frequency-dependent hydrodynamic
    coefficients, the frequency-based group model of Baghfalaki, Das and Das (2012), Kalman-filter propagation
    of roll and yaw, and natural-frequency / resonance warnings.
  </description>
  <maintainer email="rollyaw@example.com">rollyaw_ros developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>filterpy</exec_depend>
  <!-- launch/rollyaw.launch.py only (ros2 launch); the node and the CLI run without them -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
