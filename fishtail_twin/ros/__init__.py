"""rclpy adapters over :mod:`fishtail_twin.core`: nodes, launcher, recorder, replayer."""
