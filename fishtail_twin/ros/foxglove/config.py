"""The bridge's params file, ``foxglove.yaml`` (not a section of the twin's config).

Only the bridge reads it, so a config directory made before the bridge existed still loads
for everything else; the bridge then says which file is missing.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from fishtail_twin.config import _f, _validate_fields, default_config_dir, load_section
from fishtail_twin.errors import ConfigError

__all__ = ["FoxgloveConfig", "FILE_NAME", "NODE_KEY", "load_foxglove_config"]

FILE_NAME = "foxglove.yaml"
NODE_KEY = "/fishtail/foxglove"


@dataclass(frozen=True)
class FoxgloveConfig:
    """Foxglove WebSocket bridge (``foxglove.yaml``); see :mod:`fishtail_twin.ros.foxglove`."""

    host: str = _f("", None, "interface to bind: 127.0.0.1 (default) keeps it local")
    port: int = _f("1", ">=0", "TCP port; 0 = any free port")
    message_backlog_size: int = _f("1", ">=1", "per-client queue; the oldest are dropped")
    time_period_s: float = _f("s", ">0", "period of the sim-time broadcast, wall clock")

    def __post_init__(self) -> None:
        _validate_fields(self)
        if not self.host:
            raise ConfigError("expected an interface address, got ''", key="host")
        if self.port > 65535:
            raise ConfigError(f"expected a port in 0..65535, got {self.port}", key="port")


def load_foxglove_config(config_dir: str | os.PathLike | None = None) -> FoxgloveConfig:
    """``foxglove.yaml`` of ``config_dir`` (default: :func:`default_config_dir`).

    Raises:
        ConfigError: the file is missing (a config directory older than the bridge: copy
            ``msgs_config/foxglove.yaml`` into it) or a value is bad.
    """
    directory = Path(config_dir) if config_dir is not None else default_config_dir()
    return load_section(directory / FILE_NAME, FoxgloveConfig)
