"""
ROS-free physics and numerics: the hoisting mechanism, the M-EHS harvester, the sensor-node
energy budget and the parameter machinery they share. Nothing here imports rclpy or *_msgs
(``test/test_core_no_ros.py`` enforces that).
"""
