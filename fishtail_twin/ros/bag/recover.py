"""Rebuild a bag whose recorder died (SIGKILL, power loss): :func:`recover_bag`.

An MCAP file that was never finished has no summary or index, so indexed readers
(rosbags, rosbag2, Foxglove's seek) refuse it. Its complete chunks are still valid: this
module reads them record by record (:class:`~fishtail_twin.ros.bag.reader.BagReader`) and
writes them again through :class:`~fishtail_twin.ros.bag.writer.BagWriter` (same schemas,
channel QoS and type hashes, one output file per input file, with index, summary,
``rosbag2`` metadata record and a fresh ``metadata.yaml``) into a NEW bag beside the
original (``NAME_recovered/`` by default). The input is never modified or removed. What
followed the last complete chunk (at most one chunk of messages) cannot be recovered.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag.errors import TruncatedBagError
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.writer import BagWriter

__all__ = ["recover_bag", "default_output", "needs_recovery"]


def default_output(path: str | os.PathLike) -> Path:
    """Where the recovered bag goes by default: ``NAME_recovered`` beside ``NAME`` (a bag
    directory) or beside ``NAME.mcap`` (a bare file)."""
    src = Path(path)
    name = src.name if src.is_dir() else src.stem
    return src.parent / f"{name}_recovered"


def needs_recovery(reader: BagReader) -> bool:
    """Whether any file of the bag is unindexed or damaged, or its ``metadata.yaml`` is
    missing (a bag directory)."""
    reader.topics()  # scans damaged files once; fills reader.damage
    if reader.damage or not all(reader.is_indexed(f) for f in reader.files):
        return True
    return reader.path.is_dir() and not (reader.path / "metadata.yaml").is_file()


def recover_bag(
    path: str | os.PathLike,
    output: str | os.PathLike | None = None,
    *,
    compression: str = "zstd",
    progress: Callable[[int], object] | None = None,
) -> dict[str, Any]:
    """Write the readable part of the bag at ``path`` (directory or bare ``.mcap``) as a
    new, indexed bag directory ``output`` (default :func:`default_output`).

    Files that are already indexed are copied message for message too, so the new bag gets
    one consistent ``metadata.yaml``. A bag that needs no recovery is left alone
    (``"recovered": False``, nothing written). ``progress(n)`` is called with each message
    written (e.g. a progress bar's ``update``).

    Returns:
        ``{"path", "source", "recovered", "messages", "files", "damage": [str, ...]}``:
        the new bag (or the source, if nothing was needed), what it holds and, per damaged
        file of the source, where its readable part ended. The source is never changed.

    Raises:
        InputError: missing path, not MCAP, or ``output`` exists.
        TruncatedBagError: nothing at all could be read (exit code 3; nothing written).
        BagWriteError: the recovered bag cannot be written.
    """
    src = Path(path)
    reader = BagReader(src)
    if not needs_recovery(reader):
        return {
            "path": str(src),
            "source": str(src),
            "recovered": False,
            "messages": sum(t.count for t in reader.topics().values()),
            "files": [f.name for f in reader.files],
            "damage": [],
        }
    topics = reader.topics()
    damage = [d.describe() for d in reader.damage]
    if not any(t.count for t in topics.values()):
        raise TruncatedBagError(
            "nothing to recover: no complete chunk could be read ("
            + ("; ".join(damage) or "no messages")
            + "); the input is unchanged",
            file=str(reader.damage[0].file) if reader.damage else str(src),
            offset=reader.damage[0].offset if reader.damage else 0,
            size=reader.damage[0].size if reader.damage else 0,
        )
    out = Path(output) if output is not None else default_output(src)
    if out.exists():
        raise InputError(f"{out}: already exists; choose another output (-o PATH)")
    writer = BagWriter(out, compression=compression)  # refuses an existing path
    try:
        with writer:
            for t in topics.values():
                writer.add_topic(t.name, t.type, t.qos, msgdef=t.msgdef, type_hash=t.type_hash)
            for i, file in enumerate(reader.files):
                if i:
                    writer.split()
                for m in BagReader(file).messages():
                    writer.write(m.topic, m.data, m.log_time_ns, m.publish_time_ns, m.sequence)
                    if progress is not None:
                        progress(1)
            count = writer.message_count
            files = [f.name for f in writer.files]
    except BaseException:
        shutil.rmtree(out, ignore_errors=True)  # a half-written copy is of no use
        raise
    return {
        "path": str(out),
        "source": str(src),
        "recovered": True,
        "messages": count,
        "files": files,
        "damage": damage,
    }
