"""Live view of the twin in Foxglove: a WebSocket bridge built on ``foxglove-sdk``.

* :mod:`~fishtail_twin.ros.foxglove.bridge`: the server and its channels (no ROS graph);
* :mod:`~fishtail_twin.ros.foxglove.scene`: markers and link poses -> Foxglove's
  ``SceneUpdate`` and ``FrameTransforms`` (pure);
* :mod:`~fishtail_twin.ros.foxglove.node`: the ``fishtail-twin node foxglove`` ROS node;
* :mod:`~fishtail_twin.ros.foxglove.layout`: the saved layout ``foxglove/fishtail.json``;
* ``foxglove.yaml``: :class:`fishtail_twin.config.FoxgloveConfig`.
"""
