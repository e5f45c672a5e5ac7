"""fishtail_twin: a ROS 2 digital twin of a pump-driven soft robotic fishtail.

``fishtail_twin.core`` holds the numerics (never imports rclpy); ``fishtail_twin.ros``
holds thin rclpy adapters over it.
"""

__version__ = "0.1.0"
