"""Pure numerics of the twin. Nothing in this package imports rclpy."""
