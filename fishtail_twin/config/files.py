"""The params files: which section lives where, loading, writing, variants.

:data:`SECTIONS` is the one table of sections: name -> :class:`SectionFile` (file name,
node key in the file, dataclass, and whether :class:`TwinConfig` holds it). Sections that
only one tool reads (``foxglove``) are *optional*: :func:`load_config` does not read them
and :func:`load_named_section` does, so a config directory made before such a tool existed
still loads for everything else.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import yaml

from fishtail_twin.config.fe_sections import FeConfig
from fishtail_twin.config.schema import from_params, to_params
from fishtail_twin.config.sections import (
    ChainConfig,
    FoxgloveConfig,
    HydroConfig,
    PumpConfig,
    RecorderConfig,
    RobotConfig,
    SwimConfig,
    TopicsConfig,
)
from fishtail_twin.config.sensor_sections import SensorsConfig
from fishtail_twin.errors import ConfigError, InputError

__all__ = [
    "SectionFile",
    "SECTIONS",
    "CONFIG_FILES",
    "TwinConfig",
    "default_config_dir",
    "load_config",
    "load_section",
    "load_named_section",
    "section_of_file",
    "write_params_file",
    "yaml_error_where",
    "config_variant",
]

T = TypeVar("T")


@dataclass(frozen=True)
class SectionFile:
    """Where a section lives: ``file`` (in the config directory), the node ``key`` its
    ``ros__parameters`` sit under, its dataclass ``cls``, and ``in_twin`` (a field of
    :class:`TwinConfig`, loaded by :func:`load_config`) or optional."""

    file: str
    key: str
    cls: type
    in_twin: bool = True


#: Every section, by name (the ``section`` of ``section.field`` keys).
SECTIONS: dict[str, SectionFile] = {
    "robot": SectionFile("robot.yaml", "/**", RobotConfig),
    "pump": SectionFile("pump.yaml", "/fishtail/pump", PumpConfig),
    "chain": SectionFile("chain.yaml", "/fishtail/dynamics", ChainConfig),
    "hydro": SectionFile("hydro.yaml", "/fishtail/hydro", HydroConfig),
    "topics": SectionFile("topics.yaml", "/**", TopicsConfig),
    "recorder": SectionFile("recorder.yaml", "/fishtail/recorder", RecorderConfig),
    "swim": SectionFile("swim.yaml", "/fishtail/dynamics", SwimConfig),
    "foxglove": SectionFile("foxglove.yaml", "/fishtail/foxglove", FoxgloveConfig, False),
    "fe": SectionFile("fe.yaml", "/fishtail/fe", FeConfig, False),
    "sensors": SectionFile("sensors.yaml", "/fishtail/sensors", SensorsConfig, False),
}

#: The sections of :class:`TwinConfig`: name -> (file name, node key, dataclass).
CONFIG_FILES: dict[str, tuple[str, str, type]] = {
    name: (s.file, s.key, s.cls) for name, s in SECTIONS.items() if s.in_twin
}


@dataclass(frozen=True)
class TwinConfig:
    """All of the twin's configuration, one section per file (the ``in_twin`` ones)."""

    robot: RobotConfig
    pump: PumpConfig
    chain: ChainConfig
    hydro: HydroConfig
    topics: TopicsConfig
    recorder: RecorderConfig
    swim: SwimConfig
    directory: str = ""

    def __post_init__(self) -> None:
        if self.chain.n_joints != self.robot.n_links:
            raise ConfigError(
                f"expected n_joints = robot n_links = {self.robot.n_links}, "
                f"got {self.chain.n_joints}",
                file=str(Path(self.directory) / "chain.yaml"),
                key="n_joints",
            )


def default_config_dir() -> Path:
    """``$FISHTAIL_CONFIG`` if set, else the default params files shipped with the package.

    They are the repository's ``msgs_config/``; an installed wheel has them as package data
    in ``fishtail_twin/msgs_config/`` (see setup.py), a source checkout or editable install
    reads them in place. Either way there is one copy.
    """
    env = os.environ.get("FISHTAIL_CONFIG")
    if env:
        return Path(env)
    package = Path(__file__).resolve().parents[1]
    shipped = package / "msgs_config"
    return shipped if shipped.is_dir() else package.parent / "msgs_config"


def _directory(config_dir: str | os.PathLike | None) -> Path:
    return Path(config_dir) if config_dir is not None else default_config_dir()


def load_config(config_dir: str | os.PathLike | None = None) -> TwinConfig:
    """Load and check every twin section from ``config_dir`` (default
    :func:`default_config_dir`).

    Raises:
        ConfigError: naming the file and key of the first problem found.
    """
    directory = _directory(config_dir)
    if not directory.is_dir():
        raise ConfigError(
            "expected a directory of params files; it does not exist", file=str(directory)
        )
    sections: dict[str, Any] = {
        name: load_section(directory / fname, cls) for name, (fname, _, cls) in CONFIG_FILES.items()
    }
    return TwinConfig(**sections, directory=str(directory))


def load_named_section(name: str, config_dir: str | os.PathLike | None = None) -> Any:
    """One section by name (an optional one, such as ``foxglove``) from ``config_dir``.

    Raises:
        ConfigError: the file is missing (copy it from ``msgs_config/``) or a value is bad.
    """
    s = SECTIONS[name]
    return load_section(_directory(config_dir) / s.file, s.cls)


def section_of_file(file_name: str) -> str | None:
    """The name of the section held by params file ``file_name`` (or None)."""
    return next((n for n, s in SECTIONS.items() if s.file == file_name), None)


def load_section(path: str | os.PathLike, cls: type[T]) -> T:
    """Load one params file into ``cls``.

    The file must hold one node key whose value has a ``ros__parameters`` mapping.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError("file not found", file=str(path)) from None
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror}", file=str(path)) from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"YAML syntax error{yaml_error_where(exc)}", file=str(path)) from None
    if not isinstance(doc, dict) or len(doc) != 1:
        raise ConfigError(
            "expected exactly one '<node>: {ros__parameters: {...}}' entry", file=str(path)
        )
    ((node, body),) = doc.items()
    if not isinstance(body, dict) or not isinstance(body.get("ros__parameters"), dict):
        raise ConfigError("expected a 'ros__parameters' mapping", file=str(path), key=str(node))
    try:
        return from_params(cls, body["ros__parameters"])
    except ConfigError as exc:
        raise exc.in_file(str(path)) from None


def yaml_error_where(exc: yaml.YAMLError) -> str:
    """`` at line L, column C: PROBLEM`` of a PyYAML error, for a one-line message."""
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
    problem = getattr(exc, "problem", None) or str(exc)
    return f"{where}: {problem}"


def write_params_file(obj: Any, path: str | os.PathLike, node: str, header: str = "") -> Path:
    """Write one section as a ROS params file ``{node: {ros__parameters: ...}}``."""
    path = Path(path)
    body = yaml.safe_dump({node: {"ros__parameters": to_params(obj)}}, sort_keys=False)
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    path.write_text(comment + body)
    return path


def config_variant(
    dst: str | os.PathLike,
    base: str | os.PathLike | None = None,
    **sections: dict[str, Any],
) -> Path:
    """Write a params-file directory: ``base``'s files with some fields replaced.

    For example ``config_variant(tmp, hydro={"model": "standin"})`` is the default config
    with the stand-in water model. Each replaced section is checked by its dataclass.

    Returns:
        The new directory (for ``TwinLaunch(config_dir=...)``).
    """
    cfg = load_config(base)
    out = Path(dst)
    out.mkdir(parents=True, exist_ok=True)
    for f in Path(cfg.directory).glob("*.yaml"):
        shutil.copy(f, out / f.name)
    for name, changes in sections.items():
        if name not in CONFIG_FILES:
            raise InputError(
                f"unknown config section {name!r}; expected one of {list(CONFIG_FILES)}"
            )
        fname, node, _ = CONFIG_FILES[name]
        obj = dataclasses.replace(getattr(cfg, name), **changes)
        write_params_file(obj, out / fname, node, header=f"variant of {cfg.directory}/{fname}")
    load_config(out)  # the whole variant must still be consistent
    return out
