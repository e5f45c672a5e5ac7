"""rosbag2-compatible MCAP bag writer (no rclpy): :class:`BagWriter`.

Layout (what rosbag2's MCAP storage writes, docs/toolchain.md §7): a directory ``NAME/`` with
``NAME_0.mcap``, ``NAME_1.mcap``, ... and ``metadata.yaml`` (version 9). Every file has
profile ``ros2``, one ``ros2msg`` schema per type (full text from :mod:`.msgdefs`), one
``cdr`` channel per topic with metadata ``offered_qos_profiles`` and ``topic_type_hash``,
chunks compressed with zstd or lz4, a summary with chunk and message indexes, and a
``rosbag2`` metadata record holding the serialized bag metadata.

Crash safety: the MCAP library buffers the open chunk in memory and hands each finished
chunk to :class:`_FileSink`, which ``os.write``\\ s it at once (no user-space buffer). A process
killed with SIGKILL therefore leaves every finished chunk in the file; only the open one
(at most ``chunk_size`` bytes of messages) is lost, and :func:`.recover.recover_bag`
rebuilds the index. Any failed write (disk full, I/O error) raises :class:`BagWriteError`
at once.

Times are int nanoseconds. Which clock ``log_time`` uses is the caller's choice (the
recorder uses sim time in lockstep mode, see :mod:`fishtail_twin.ros.recorder`).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap import __version__ as mcap_version
from mcap.writer import CompressionType, Writer

from fishtail_twin import __version__
from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag import msgdefs
from fishtail_twin.ros.bag.errors import BagWriteError
from fishtail_twin.ros.bag.qos import dump_qos

__all__ = ["BagWriter", "COMPRESSIONS", "ROS_DISTRO", "METADATA_VERSION"]

COMPRESSIONS = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": None}
ROS_DISTRO = "jazzy"
METADATA_VERSION = 9
#: Smallest free space accepted at start-up, besides two chunks, bytes.
MIN_FREE_BYTES = 1 << 20


class _FileSink:
    """Unbuffered, append-only file the MCAP writer writes into (``write``/``tell``/``flush``)."""

    def __init__(self, path: Path):
        self.path = path
        self._pos = 0
        try:
            self._fd: int | None = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except OSError as exc:
            raise BagWriteError(f"{path}: cannot create: {exc.strerror}") from None

    def write(self, data: bytes | memoryview) -> int:
        view = memoryview(data)
        total = len(view)
        fd = self._fd
        if fd is None:
            raise BagWriteError(f"{self.path}: write after close")
        while view:
            try:
                n = os.write(fd, view)
            except OSError as exc:
                raise BagWriteError(
                    f"{self.path}: write failed after {self._pos} bytes: {exc.strerror}"
                ) from None
            self._pos += n
            view = view[n:]
        return total

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        pass

    def close(self, sync: bool = True) -> None:
        if self._fd is None:
            return
        fd, self._fd = self._fd, None
        try:
            if sync:
                os.fsync(fd)
        finally:
            os.close(fd)


@dataclass
class _Topic:
    name: str
    type: str
    qos: list[dict[str, Any]]
    msgdef: str
    type_hash: str
    count: int = 0


@dataclass
class _FileStats:
    path: str
    start_ns: int | None = None
    end_ns: int | None = None
    count: int = 0

    def add(self, t: int) -> None:
        self.start_ns = t if self.start_ns is None else min(self.start_ns, t)
        self.end_ns = t if self.end_ns is None else max(self.end_ns, t)
        self.count += 1


@dataclass
class _OpenFile:
    sink: _FileSink
    writer: Writer
    stats: _FileStats
    schemas: dict[str, int] = field(default_factory=dict)
    channels: dict[str, int] = field(default_factory=dict)


class BagWriter:
    """Write a rosbag2-style MCAP bag directory. Use as a context manager.

    Args:
        path: the bag directory to create; it must not exist (or be empty).
        chunk_size: uncompressed chunk size at which a chunk is written, bytes.
        compression: ``"zstd"``, ``"lz4"`` or ``"none"``.
        max_bag_size: start a new file once one reaches this size, bytes (checked when a
            chunk is written, so a file ends at the first chunk boundary past it); 0 = never.
        max_bag_duration_s: start a new file once its log-time span reaches this; 0 = never.

    Raises:
        InputError: bad options, or the path exists / cannot be created.
        BagWriteError: too little free space at start-up, or a write fails later.
    """

    def __init__(
        self,
        path: str | os.PathLike,
        *,
        chunk_size: int = 768 * 1024,
        compression: str = "zstd",
        max_bag_size: int = 0,
        max_bag_duration_s: float = 0.0,
    ):
        if compression not in COMPRESSIONS:
            raise InputError(f"expected compression in {list(COMPRESSIONS)}, got {compression!r}")
        if chunk_size < 1 or max_bag_size < 0 or max_bag_duration_s < 0:
            raise InputError("expected chunk_size >= 1, max_bag_size >= 0, max_bag_duration >= 0")
        self.path = Path(path)
        self.chunk_size = int(chunk_size)
        self.compression = compression
        self.max_bag_size = int(max_bag_size)
        self.max_bag_duration_ns = int(round(max_bag_duration_s * 1e9))
        self._topics: dict[str, _Topic] = {}
        self._files: list[_FileStats] = []
        self._open: _OpenFile | None = None
        self._broken = False
        self._closed = False
        self._prepare_directory()
        self._open_file()
        self._write_metadata_yaml()  # so that even a killed recording is a recognisable bag

    # ------------------------------------------------------------------ set-up
    def _prepare_directory(self) -> None:
        p = self.path
        if p.exists() and (not p.is_dir() or any(p.iterdir())):
            raise InputError(f"{p}: already exists; choose a new output path")
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"{p}: cannot create the bag directory: {exc.strerror}") from None
        if not os.access(p, os.W_OK):
            raise InputError(f"{p}: the bag directory is not writable")
        free = shutil.disk_usage(p).free
        need = MIN_FREE_BYTES + 2 * self.chunk_size
        if free < need:
            raise BagWriteError(f"{p}: only {free} bytes free on the disk; need at least {need}")

    def _open_file(self) -> None:
        name = f"{self.path.name}_{len(self._files)}.mcap"
        sink = _FileSink(self.path / name)
        codec = COMPRESSIONS[self.compression]
        writer = Writer(
            sink,  # type: ignore[arg-type]  # file-like: write/tell/flush is all mcap uses
            chunk_size=self.chunk_size,
            compression=codec if codec is not None else CompressionType.NONE,
        )
        writer.start(profile="ros2", library=f"fishtail_twin {__version__}; mcap {mcap_version}")
        stats = _FileStats(path=name)
        self._files.append(stats)
        self._open = _OpenFile(sink=sink, writer=writer, stats=stats)
        for topic in self._topics.values():
            self._register(topic)

    def _register(self, topic: _Topic) -> None:
        f = self._open
        assert f is not None
        if topic.type not in f.schemas:
            f.schemas[topic.type] = f.writer.register_schema(
                name=topic.type, encoding="ros2msg", data=topic.msgdef.encode()
            )
        f.channels[topic.name] = f.writer.register_channel(
            topic=topic.name,
            message_encoding="cdr",
            schema_id=f.schemas[topic.type],
            metadata={
                "offered_qos_profiles": dump_qos(topic.qos),
                "topic_type_hash": topic.type_hash,
            },
        )

    # ------------------------------------------------------------------ API
    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def topics(self) -> list[str]:
        """Names of the topics added so far."""
        return list(self._topics)

    @property
    def message_count(self) -> int:
        """Messages written so far (all files)."""
        return sum(f.count for f in self._files)

    @property
    def files(self) -> list[Path]:
        """The MCAP files of the bag so far."""
        return [self.path / f.path for f in self._files]

    def add_topic(
        self,
        name: str,
        type_name: str,
        offered_qos: Iterable[dict[str, Any]] = (),
        *,
        msgdef: str | None = None,
        type_hash: str | None = None,
    ) -> None:
        """Declare a topic before writing to it (its schema comes from the installed .msg).

        Args:
            name: absolute topic name.
            type_name: ``pkg/msg/Type``.
            offered_qos: publishers' QoS profiles in rosbag2 v9 form (see :mod:`.qos`).
            msgdef, type_hash: override the definitions read from the installed packages.
        """
        self._check_usable()
        if name in self._topics:
            raise InputError(f"topic {name!r} was already added")
        topic = _Topic(
            name=name,
            type=type_name,
            qos=list(offered_qos),
            msgdef=msgdef if msgdef is not None else msgdefs.message_definition(type_name),
            type_hash=type_hash if type_hash is not None else msgdefs.type_hash(type_name),
        )
        self._topics[name] = topic
        self._guarded(self._register, topic)

    def write(
        self,
        topic: str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
        sequence: int = 0,
    ) -> None:
        """Append one serialized (CDR) message to ``topic``."""
        self._check_usable()
        if topic not in self._topics:
            raise InputError(f"topic {topic!r} was not added")
        f = self._open
        assert f is not None
        if (
            self.max_bag_duration_ns
            and f.stats.start_ns is not None
            and log_time_ns - f.stats.start_ns >= self.max_bag_duration_ns
        ):
            self._split()
            f = self._open
            assert f is not None
        self._guarded(
            f.writer.add_message,
            channel_id=f.channels[topic],
            log_time=int(log_time_ns),
            data=data,
            publish_time=int(log_time_ns if publish_time_ns is None else publish_time_ns),
            sequence=int(sequence) & 0xFFFFFFFF,
        )
        f.stats.add(int(log_time_ns))
        self._topics[topic].count += 1
        if self.max_bag_size and f.sink.tell() >= self.max_bag_size:
            self._split()

    def close(self) -> None:
        """Finish the open file (index, summary) and write ``metadata.yaml``."""
        if self._closed:
            return
        self._closed = True
        f, self._open = self._open, None
        if f is not None:
            if self._broken:
                f.sink.close(sync=False)
                return
            self._finish(f)
        self._write_metadata_yaml()

    # ------------------------------------------------------------------ internals
    def _check_usable(self) -> None:
        if self._closed or self._broken:
            raise BagWriteError(f"{self.path}: the bag writer is closed")

    def _guarded(self, fn: Any, *args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except BagWriteError:
            self._broken = True
            raise

    def _finish(self, f: _OpenFile) -> None:
        try:
            f.writer.add_metadata("rosbag2", {"serialized_metadata": self._serialized_metadata()})
            f.writer.finish()
        except BagWriteError:
            self._broken = True
            f.sink.close(sync=False)
            raise
        f.sink.close()

    def split(self) -> None:
        """Finish the open file now and continue in the next ``NAME_i.mcap``."""
        self._check_usable()
        self._split()

    def _split(self) -> None:
        f = self._open
        assert f is not None
        self._finish(f)
        self._open_file()
        self._write_metadata_yaml()

    def metadata(self) -> dict[str, Any]:
        """The bag metadata (the mapping under ``rosbag2_bagfile_information``)."""
        starts = [f.start_ns for f in self._files if f.start_ns is not None]
        ends = [f.end_ns for f in self._files if f.end_ns is not None]
        start = min(starts) if starts else 0
        end = max(ends) if ends else 0
        return {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": end - start},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": self.message_count,
            "topics_with_message_count": [
                {
                    "topic_metadata": {
                        "name": t.name,
                        "type": t.type,
                        "serialization_format": "cdr",
                        "offered_qos_profiles": t.qos,
                        "type_description_hash": t.type_hash,
                    },
                    "message_count": t.count,
                }
                for t in self._topics.values()
            ],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [f.path for f in self._files],
            "files": [
                {
                    "path": f.path,
                    "starting_time": {"nanoseconds_since_epoch": f.start_ns or 0},
                    "duration": {"nanoseconds": (f.end_ns or 0) - (f.start_ns or 0)},
                    "message_count": f.count,
                }
                for f in self._files
            ],
            "custom_data": None,
            "ros_distro": ROS_DISTRO,
        }

    def _serialized_metadata(self) -> str:
        return yaml.safe_dump(self.metadata(), sort_keys=False)

    def _write_metadata_yaml(self) -> None:
        text = yaml.safe_dump({"rosbag2_bagfile_information": self.metadata()}, sort_keys=False)
        tmp = self.path / "metadata.yaml.tmp"
        try:
            tmp.write_text(text)
            tmp.replace(self.path / "metadata.yaml")
        except OSError as exc:
            raise BagWriteError(
                f"{self.path}: cannot write metadata.yaml: {exc.strerror}"
            ) from None
