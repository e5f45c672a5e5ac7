"""``ros2 topic|param|node`` habits without a ROS install: the ``fishtail-twin topic``,
``param`` and ``node list|info`` commands (ros2cli's syntax and output).

* :mod:`.graph`: a short-lived hidden node that finds the twin on the domain, names close
  matches of an unknown topic or node, and never waits past its deadline.
* :mod:`.message_text`: messages as ros2cli prints them (YAML documents, CSV lines).
* :mod:`.topic`: ``list``, ``echo``, ``hz``, ``info``.
* :mod:`.param`: ``list``, ``get``, ``set``, ``dump`` through the nodes' parameter services.
* :mod:`.node_info`: ``node list``, ``node info``.
"""
