"""Start rollyaw_node with its parameters file, and optionally the demo wave source (ros2 launch, no ROS-free use).

    ros2 launch rollyaw_ros rollyaw.launch.py                      # the node on the default vessel
    ros2 launch rollyaw_ros rollyaw.launch.py demo:=true           # with wave_source: what scripts/demo.sh runs
    ros2 launch rollyaw_ros rollyaw.launch.py params_file:=/path/ship.yaml namespace:=ship1 imu_topic:=/imu/data

Arguments (``ros2 launch rollyaw_ros rollyaw.launch.py --show-args`` lists them):

* ``params_file``: the node's ROS 2 parameters file (default: the installed ``config/rollyaw.yaml``, every
  parameter documented where it is set);
* ``namespace``: pushed onto both nodes, so their relative topics (``wave/*``, ``imu``, ``rollyaw/*``) move with
  it; ``/diagnostics`` stays absolute;
* ``imu_topic``: the topic the node reads as ``imu`` (a remapping; default ``imu``, relative);
* ``use_sim_time``: both nodes on ``/clock`` (default false);
* ``log_level``: the nodes' ROS log level (default info);
* ``demo``: also start ``wave_source`` with ``wave_source_params_file`` (default the installed
  ``config/wave_source.yaml``: a sweep through resonance with a simulated IMU on ``imu``).

``rollyaw_node`` and ``wave_source`` take SIGINT and SIGTERM in every phase and end with status 0
(docs/node.md, *Start-up and shutdown*), so launch's shutdown never escalates to SIGKILL.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = 'rollyaw_ros'
ARGUMENTS = (
    ('params_file', PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'rollyaw.yaml']),
     "rollyaw_node's ROS 2 parameters file"),
    ('namespace', '', 'namespace of both nodes (their relative topics move with it)'),
    ('imu_topic', 'imu', 'the topic rollyaw_node reads as imu (sensor_msgs/Imu)'),
    ('use_sim_time', 'false', 'both nodes on /clock'),
    ('log_level', 'info', 'ROS log level of both nodes: debug, info, warn, error, fatal'),
    ('demo', 'false', 'also start the demo wave_source (true/false)'),
    ('wave_source_params_file', PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'wave_source.yaml']),
     "wave_source's ROS 2 parameters file (with demo:=true)"),
)


def generate_launch_description():
    """The launch description: the arguments, rollyaw_node, and wave_source when ``demo`` is true."""
    arg = LaunchConfiguration
    common = {'namespace': arg('namespace'), 'output': 'screen', 'emulate_tty': True,
              'ros_arguments': ['--log-level', arg('log_level')]}
    sim_time = {'use_sim_time': arg('use_sim_time')}
    return LaunchDescription([
        *(DeclareLaunchArgument(name, default_value=default, description=text) for name, default, text in ARGUMENTS),
        Node(package=PACKAGE, executable='rollyaw_node', name='rollyaw_node',
             parameters=[arg('params_file'), sim_time], remappings=[('imu', arg('imu_topic'))], **common),
        Node(package=PACKAGE, executable='wave_source', name='wave_source',
             parameters=[arg('wave_source_params_file'), sim_time], condition=IfCondition(arg('demo')), **common),
    ])
