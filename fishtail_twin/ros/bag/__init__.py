"""rosbag2-compatible MCAP bags without rosbag2: writer, reader, recovery, info, export, plot.

Nothing here imports rclpy except the functions that decode messages for plots and CSV
export; the recorder and player nodes live in :mod:`fishtail_twin.ros.recorder` and
:mod:`fishtail_twin.ros.player`.
"""

from fishtail_twin.ros.bag.errors import BagWriteError, TruncatedBagError
from fishtail_twin.ros.bag.reader import BagMessage, BagReader, TopicInfo
from fishtail_twin.ros.bag.writer import BagWriter

__all__ = [
    "BagWriter",
    "BagReader",
    "BagMessage",
    "TopicInfo",
    "BagWriteError",
    "TruncatedBagError",
]
