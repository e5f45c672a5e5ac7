"""Read rosbag2-style MCAP bags, whole or damaged (no rclpy): :class:`BagReader`.

A bag is a directory (``metadata.yaml`` plus ``NAME_i.mcap`` files) or a bare ``.mcap``
file. A finished file is read through its index, in log-time order. A file without a
usable index (the recorder was killed, or the file is cut short or corrupt) is read
record by record from the start: every complete, CRC-valid chunk is used, each chunk's
messages in log-time order, and reading stops at the first record that cannot be read.
:attr:`BagReader.damage` then says where, and :meth:`BagReader.raise_if_damaged` turns
it into a :class:`~fishtail_twin.ros.bag.errors.TruncatedBagError` (exit code 3).

Missing paths and files that are not MCAP raise :class:`~fishtail_twin.errors.InputError`
(exit code 2) when the reader is made.
"""

from __future__ import annotations

import io
import os
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.reader import SeekingReader
from mcap.records import Channel, Chunk, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk

from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag.errors import TruncatedBagError
from fishtail_twin.ros.bag.qos import parse_qos

__all__ = ["BagReader", "BagMessage", "TopicInfo", "Damage", "bag_files", "MCAP_MAGIC"]

MCAP_MAGIC = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: raw CDR bytes and its times (ns)."""

    topic: str
    type: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    data: bytes

    @classmethod
    def from_record(cls, channel: Channel, schema: Schema | None, msg: Message) -> BagMessage:
        """From the MCAP records of one message."""
        return cls(
            topic=channel.topic,
            type=schema.name if schema else "",
            log_time_ns=msg.log_time,
            publish_time_ns=msg.publish_time,
            sequence=msg.sequence,
            data=msg.data,
        )


@dataclass
class TopicInfo:
    """One recorded topic."""

    name: str
    type: str
    count: int = 0
    qos: list[dict[str, Any]] = field(default_factory=list)
    type_hash: str = ""
    msgdef: str = ""


@dataclass(frozen=True)
class Damage:
    """Where reading of one file stopped: byte ``offset`` of ``size``, and why."""

    file: str
    offset: int
    size: int
    reason: str

    def describe(self) -> str:
        return f"{self.file}: stopped at byte {self.offset} of {self.size} ({self.reason})"


def _index_of(path: Path) -> tuple[int, str]:
    m = re.search(r"_(\d+)\.mcap$", path.name)
    return (int(m.group(1)) if m else -1, path.name)


def bag_files(path: str | os.PathLike) -> list[Path]:
    """The MCAP files of a bag directory (listed in metadata.yaml, then any others found),
    or ``[path]`` for a bare file.

    Raises:
        InputError: the path does not exist, holds no MCAP file, or a file is not MCAP.
    """
    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: no such bag (file or directory)")
    if p.is_dir():
        listed: list[Path] = []
        meta = p / "metadata.yaml"
        if meta.is_file():
            try:
                info = yaml.safe_load(meta.read_text()) or {}
                names = info.get("rosbag2_bagfile_information", {}).get("relative_file_paths", [])
                listed = [p / n for n in names if (p / n).is_file()]
            except (yaml.YAMLError, AttributeError, OSError):
                listed = []
        others = sorted((f for f in p.glob("*.mcap") if f not in listed), key=_index_of)
        files = listed + others
        if not files:
            raise InputError(f"{p}: the directory holds no .mcap file")
    else:
        files = [p]
    for f in files:
        with open(f, "rb") as fh:
            if fh.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
                raise InputError(f"{f}: not an MCAP file (bad magic bytes)")
    return files


def _summary(fh: io.BufferedReader) -> Any:
    """The file's summary if it has a usable index, else None (unfinished or damaged)."""
    try:
        summary = SeekingReader(fh, validate_crcs=True).get_summary()
    except Exception:  # any failure to parse the footer/summary means: no usable index
        return None
    if summary is None or (
        summary.statistics and summary.statistics.message_count and not (summary.chunk_indexes)
    ):
        return None
    return summary


class _Salvage:
    """Record-by-record reading of one file that keeps everything before the damage."""

    def __init__(self, path: Path):
        self.path = path
        self.size = path.stat().st_size
        self.damage: Damage | None = None
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self.metadata: list[Metadata] = []

    def records(self) -> Iterator[Schema | Channel | Message]:
        """Schemas, channels and messages (sorted by log time within each chunk)."""
        with open(self.path, "rb") as fh:
            reader = StreamReader(fh, emit_chunks=True, record_size_limit=max(self.size, 1))
            it = reader.records
            pos = 0
            while True:
                try:
                    record = next(it)
                    if isinstance(record, Chunk):
                        inner = breakup_chunk(record, validate_crc=True)
                    else:
                        inner = [record]
                except StopIteration:
                    return
                except Exception as exc:  # any decoding failure marks the damage point
                    reason = str(exc) or type(exc).__name__
                    if pos >= self.size:
                        reason = "the file was never finished: it ends without a footer"
                    elif fh.tell() >= self.size:
                        reason = f"the file ends inside a record; {reason}"
                    self.damage = Damage(str(self.path), pos, self.size, reason)
                    return
                pos = fh.tell()
                messages = []
                for r in inner:
                    if isinstance(r, Schema):
                        self.schemas[r.id] = r
                        yield r
                    elif isinstance(r, Channel):
                        self.channels[r.id] = r
                        yield r
                    elif isinstance(r, Message):
                        messages.append(r)
                    elif isinstance(r, Metadata):
                        self.metadata.append(r)
                messages.sort(key=lambda m: m.log_time)
                yield from messages


def _topic_info(channel: Channel, schema: Schema | None) -> TopicInfo:
    return TopicInfo(
        name=channel.topic,
        type=schema.name if schema else "",
        qos=parse_qos(channel.metadata.get("offered_qos_profiles", "")),
        type_hash=channel.metadata.get("topic_type_hash", ""),
        msgdef=schema.data.decode(errors="replace") if schema else "",
    )


class BagReader:
    """Read the messages of a bag directory or MCAP file.

    Args:
        path: bag directory or ``.mcap`` file.

    Raises:
        InputError: missing path, or not an MCAP file.
    """

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        self.files = bag_files(self.path)
        self.damage: list[Damage] = []
        self._topics: dict[str, TopicInfo] | None = None
        self._indexed: dict[Path, bool] = {}

    def is_indexed(self, file: Path) -> bool:
        """Whether ``file`` has a usable summary and index."""
        if file not in self._indexed:
            with open(file, "rb") as fh:
                self._indexed[file] = _summary(fh) is not None
        return self._indexed[file]

    def topics(self) -> dict[str, TopicInfo]:
        """Topics with their message counts (a damaged file is scanned to count)."""
        if self._topics is None:
            topics: dict[str, TopicInfo] = {}
            for file in self.files:
                with open(file, "rb") as fh:
                    summary = _summary(fh)
                if summary is not None:
                    counts = summary.statistics.channel_message_counts if summary.statistics else {}
                    for cid, ch in summary.channels.items():
                        info = topics.setdefault(
                            ch.topic, _topic_info(ch, summary.schemas.get(ch.schema_id))
                        )
                        info.count += counts.get(cid, 0)
                    continue
                salvage = _Salvage(file)
                for rec in salvage.records():
                    if isinstance(rec, Channel):
                        topics.setdefault(
                            rec.topic, _topic_info(rec, salvage.schemas.get(rec.schema_id))
                        )
                    elif isinstance(rec, Message):
                        topics[salvage.channels[rec.channel_id].topic].count += 1
                self._note(salvage.damage)
            self._topics = topics
        return self._topics

    def _note(self, damage: Damage | None) -> None:
        if damage is not None and damage not in self.damage:
            self.damage.append(damage)

    def messages(
        self, topics: Iterable[str] | None = None, start_ns: int | None = None
    ) -> Iterator[BagMessage]:
        """Messages file after file, in log-time order within each file (each chunk, if the
        file has no index); ``topics`` filters by name, ``start_ns`` skips earlier ones."""
        wanted = set(topics) if topics is not None else None
        for file in self.files:
            if self.is_indexed(file):
                yield from self._indexed_messages(file, wanted, start_ns)
            else:
                yield from self._salvaged_messages(file, wanted, start_ns)

    def _indexed_messages(
        self, file: Path, wanted: set[str] | None, start_ns: int | None
    ) -> Iterator[BagMessage]:
        with open(file, "rb") as fh:
            reader = SeekingReader(fh, validate_crcs=True)
            it = reader.iter_messages(topics=wanted, start_time=start_ns, log_time_order=True)
            while True:
                try:
                    schema, channel, msg = next(it)
                except StopIteration:
                    return
                except Exception as exc:  # a corrupt chunk inside an indexed file
                    size = file.stat().st_size
                    self._note(Damage(str(file), fh.tell(), size, str(exc) or type(exc).__name__))
                    return
                yield BagMessage.from_record(channel, schema, msg)

    def _salvaged_messages(
        self, file: Path, wanted: set[str] | None, start_ns: int | None
    ) -> Iterator[BagMessage]:
        salvage = _Salvage(file)
        for rec in salvage.records():
            if not isinstance(rec, Message):
                continue
            channel = salvage.channels.get(rec.channel_id)
            if channel is None or (wanted is not None and channel.topic not in wanted):
                continue
            if start_ns is not None and rec.log_time < start_ns:
                continue
            yield BagMessage.from_record(channel, salvage.schemas.get(channel.schema_id), rec)
        self._note(salvage.damage)

    def raise_if_damaged(self, done: str = "") -> None:
        """Raise :class:`TruncatedBagError` if any file stopped early (``done`` says what
        was achieved before, e.g. "played 1200 messages")."""
        if self.damage:
            d = self.damage[0]
            extra = f"; {done}" if done else ""
            raise TruncatedBagError(
                "; ".join(x.describe() for x in self.damage) + extra,
                file=d.file,
                offset=d.offset,
                size=d.size,
            )
