"""Rebuild a bag whose recorder died (SIGKILL, power loss): :func:`recover_bag`.

An MCAP file that was never finished has no summary or index, so indexed readers
(rosbags, rosbag2, Foxglove's seek) refuse it. Its complete chunks are still valid: this
module reads them record by record (:class:`~fishtail_twin.ros.bag.reader.BagReader`),
writes them again through :class:`~fishtail_twin.ros.bag.writer.BagWriter` (same schemas,
channel QoS and type hashes, one output file per input file, with index, summary,
``rosbag2`` metadata record and a fresh ``metadata.yaml``) and swaps the result in. What
followed the last complete chunk (at most one chunk of messages) cannot be recovered.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.writer import BagWriter

__all__ = ["recover_bag"]


def recover_bag(
    path: str | os.PathLike,
    *,
    compression: str = "zstd",
    progress: Callable[[int], object] | None = None,
) -> dict[str, Any]:
    """Rewrite the bag at ``path`` (directory or bare ``.mcap``) with a complete index.

    Files that are already indexed are copied message for message too, so the whole bag
    gets one consistent ``metadata.yaml``. ``progress(n)`` is called with each message
    written (e.g. a progress bar's ``update``).

    Returns:
        ``{"path", "messages", "files", "damage": [str, ...]}``: what was written and, per
        damaged file, where its readable part ended.

    Raises:
        InputError: missing path, or not MCAP.
        BagWriteError: the recovered bag cannot be written.
    """
    src = Path(path)
    reader = BagReader(src)
    topics = reader.topics()  # scans damaged files once; fills reader.damage
    name = src.name if src.is_dir() else src.stem
    work = src.parent / f".{name}.recover-{os.getpid()}"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    try:
        out = work / name
        with BagWriter(out, compression=compression) as writer:
            for t in topics.values():
                writer.add_topic(t.name, t.type, t.qos, msgdef=t.msgdef, type_hash=t.type_hash)
            for i, file in enumerate(reader.files):
                if i:
                    writer.split()
                single = BagReader(file)
                for m in single.messages():
                    writer.write(m.topic, m.data, m.log_time_ns, m.publish_time_ns, m.sequence)
                    if progress is not None:
                        progress(1)
            count = writer.message_count
            files = [f.name for f in writer.files]
        if src.is_dir():
            old = work / f"{name}.old"
            src.rename(old)
            out.rename(src)
        else:
            os.replace(out / files[0], src)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return {
        "path": str(src),
        "messages": count,
        "files": files,
        "damage": [d.describe() for d in reader.damage],
    }
