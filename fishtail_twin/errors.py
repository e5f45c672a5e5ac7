"""Error types. Each carries the process exit code the CLI uses for it.

Exit codes: 2 = bad input (config, tables, arguments, missing or non-MCAP files),
3 = partial result (a truncated recording played up to a point), 1 = a run failed.
"""

from __future__ import annotations

__all__ = [
    "FishtailError",
    "ConfigError",
    "InputError",
    "CalibrationError",
    "SimulationError",
    "HydroError",
    "PartialResultError",
]


class FishtailError(Exception):
    """Base class of every error the CLI reports without a traceback."""

    exit_code: int = 1


class ConfigError(FishtailError):
    """A config file is missing, unreadable or holds a bad value.

    Args:
        message: what was expected.
        file: the YAML file concerned, if any.
        key: the parameter key concerned, if any.
    """

    exit_code = 2

    def __init__(self, message: str, *, file: str | None = None, key: str | None = None):
        self.message = message
        self.file = file
        self.key = key
        super().__init__(self._format())

    def _format(self) -> str:
        where = []
        if self.file:
            where.append(str(self.file))
        if self.key:
            where.append(f"key '{self.key}'")
        return (": ".join(where) + ": " if where else "") + self.message

    def in_file(self, file: str) -> ConfigError:
        """Return the same error, tagged with ``file`` if it has none yet."""
        return ConfigError(self.message, file=self.file or file, key=self.key)


class InputError(FishtailError):
    """Bad user input other than config (arguments, files, tables)."""

    exit_code = 2


class CalibrationError(InputError):
    """An FE table cannot be used for calibration."""


class SimulationError(FishtailError):
    """A run produced a non-finite or diverging quantity."""

    exit_code = 1


class HydroError(SimulationError):
    """The panel method got bad geometry or kinematics, or produced non-finite strengths."""


class PartialResultError(FishtailError):
    """Work stopped part-way through its input (a truncated recording played up to a point)."""

    exit_code = 3
