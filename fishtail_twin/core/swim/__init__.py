"""Free swimming: the whole fish in surge, sway and yaw, coupled to the tail chain, with the
viscous drag that potential flow lacks (docs/free_swimming.md). No rclpy here."""
