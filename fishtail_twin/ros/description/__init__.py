"""The tail as ROS tools know a robot: its URDF, its frames and their messages.

* :mod:`.urdf`: the URDF of the chain, from the config (:func:`~.urdf.tail_urdf`).
* :mod:`.frames`: the transforms of the URDF's tree from a joint state (and the fish's
  pose from odometry), as plain tuples; no rclpy.
* :mod:`.tfmsg`: ``tf2_msgs/msg/TFMessage`` in CDR, written and read here (there is no
  ``tf2_msgs`` wheel); its ``.msg`` and type description ship in ``share/``.
* :mod:`.bag_frames`: what the recorder adds to every bag: ``/robot_description``,
  ``/tf`` and ``/tf_static``.
"""
