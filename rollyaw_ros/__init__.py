"""rollyaw_ros: coupled roll-yaw response of a ship in beam waves (Baghfalaki, Das & Das 2012) for ROS 2.

The numerical core (``vessel``, ``rao``, ``natfreq``, ``groups``, ``timedomain``, ``kalman``, ``strip``)
imports no rclpy; ``node`` and ``wave_source`` are the ROS 2 shell; ``cli`` is the offline command line.
"""
__version__ = '0.1.0'
