"""Errors of the bag writer and readers (each carries its CLI exit code)."""

from __future__ import annotations

from fishtail_twin.errors import FishtailError, PartialResultError

__all__ = ["BagWriteError", "TruncatedBagError"]


class BagWriteError(FishtailError):
    """The recording cannot be written (unwritable path, disk full, I/O error): exit 1."""

    exit_code = 1


class TruncatedBagError(PartialResultError):
    """A recording ends early or is corrupt; everything before ``offset`` was usable: exit 3.

    Args:
        message: where and why reading stopped.
        file: the MCAP file concerned.
        offset: byte offset of the first unreadable record.
        size: size of the file, bytes.
    """

    def __init__(self, message: str, *, file: str = "", offset: int = 0, size: int = 0):
        self.file = file
        self.offset = offset
        self.size = size
        super().__init__(message)
