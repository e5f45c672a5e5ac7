"""What a bag holds, like ``ros2 bag info``: :func:`bag_info` and :func:`format_info`."""

from __future__ import annotations

import os
from typing import Any, TypedDict

from mcap.reader import SeekingReader

from fishtail_twin.ros.bag.reader import BagReader

__all__ = ["BagInfo", "TopicSummary", "FileSummary", "bag_info", "format_info"]


class TopicSummary(TypedDict):
    """One topic of a bag: ``rate_hz`` is its count over the bag's duration."""

    name: str
    type: str
    count: int
    rate_hz: float


class _Counts(TypedDict):
    messages: int
    start_ns: int | None
    end_ns: int | None
    chunks: int | None
    compression: str


class FileSummary(_Counts):
    """One MCAP file of a bag (``chunks`` is None for a file without an index, which is
    scanned)."""

    path: str
    size_bytes: int
    indexed: bool


class BagInfo(TypedDict):
    """What ``fishtail-twin bag info --json`` prints; times in ns of log time."""

    topics: list[TopicSummary]
    duration_s: float
    start_ns: int
    end_ns: int
    message_count: int
    files: list[FileSummary]
    damage: list[str]


def _file_summary(file: Any) -> _Counts | None:
    with open(file, "rb") as fh:
        try:
            summary = SeekingReader(fh).get_summary()
        except Exception:  # unfinished or damaged: no summary
            return None
    if summary is None or summary.statistics is None:
        return None
    st = summary.statistics
    codecs = sorted({c.compression or "none" for c in summary.chunk_indexes})
    return _Counts(
        messages=st.message_count,
        start_ns=st.message_start_time if st.message_count else None,
        end_ns=st.message_end_time if st.message_count else None,
        chunks=len(summary.chunk_indexes),
        compression=",".join(codecs) or "none",
    )


def bag_info(path: str | os.PathLike) -> BagInfo:
    """Topics, counts, times and files of the bag at ``path``.

    Raises:
        InputError: missing path, or not MCAP.
    """
    reader = BagReader(path)
    topics = reader.topics()
    files: list[FileSummary] = []
    starts: list[int] = []
    ends: list[int] = []
    for file in reader.files:
        summary = _file_summary(file) if reader.is_indexed(file) else None
        if summary is None:
            times = [m.log_time_ns for m in BagReader(file).messages()]
            summary = _Counts(
                messages=len(times),
                start_ns=min(times) if times else None,
                end_ns=max(times) if times else None,
                chunks=None,
                compression="unknown (no index)",
            )
        files.append(
            FileSummary(
                path=str(file),
                size_bytes=file.stat().st_size,
                indexed=reader.is_indexed(file),
                **summary,
            )
        )
        start_ns, end_ns = summary["start_ns"], summary["end_ns"]
        if start_ns is not None and end_ns is not None:
            starts.append(start_ns)
            ends.append(end_ns)
    start = min(starts) if starts else 0
    end = max(ends) if ends else 0
    duration = (end - start) * 1e-9
    return BagInfo(
        topics=[
            TopicSummary(
                name=t.name,
                type=t.type,
                count=t.count,
                rate_hz=t.count / duration if duration > 0 else 0.0,
            )
            for t in sorted(topics.values(), key=lambda t: t.name)
        ],
        duration_s=duration,
        start_ns=start,
        end_ns=end,
        message_count=sum(t.count for t in topics.values()),
        files=files,
        damage=[d.describe() for d in reader.damage],
    )


def _size(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n} B"  # pragma: no cover


def format_info(info: BagInfo) -> str:
    """The text ``fishtail-twin bag info`` prints (the layout of ``ros2 bag info``)."""
    files = info["files"]
    lines = [
        f"Files:             {', '.join(os.path.basename(f['path']) for f in files)}",
        f"Bag size:          {_size(sum(f['size_bytes'] for f in files))}",
        "Storage id:        mcap",
        f"Compression:       {', '.join(sorted({f['compression'] for f in files}))}",
        f"Duration:          {info['duration_s']:.3f}s",
        f"Start:             {info['start_ns'] * 1e-9:.9f} s ({info['start_ns']} ns)",
        f"End:               {info['end_ns'] * 1e-9:.9f} s ({info['end_ns']} ns)",
        f"Messages:          {info['message_count']}",
    ]
    for i, t in enumerate(info["topics"]):
        head = "Topic information: " if i == 0 else " " * 19
        lines.append(
            f"{head}Topic: {t['name']} | Type: {t['type']} | Count: {t['count']} | "
            f"Rate: {t['rate_hz']:.1f} Hz | Serialization Format: cdr"
        )
    for d in info["damage"]:
        lines.append(f"Damaged:           {d} (run 'fishtail-twin bag recover')")
    return "\n".join(lines)
