"""The twin re-run on a recording's input: what drives it, what it predicts, on which axis.

:func:`setup` reads a :class:`~fishtail_twin.robot.recording.Recording` once:

* **the input** (``--input``): the measured ``pressure`` (the pump model bypassed) or the
  pump ``command`` (through the pump's lag). ``auto`` takes the pressure, or the command
  when asked to prefer it (``fit`` of a ``pump.*`` key) or when there is no pressure. A
  measured input is corrected for its sensor's configured bias and latency
  (``sensors.yaml``: p(t) = p_meas(t + latency) - bias); its filter is not undone, so it
  should be fast next to the pump (the default transducer has none).
* **the time axis**: the twin starts at rest one step before the input's first sample
  (for the twin's own recordings that is its t = 0, where the first pressure is at
  t_1 = dt); every stamp is taken relative to that origin.
* **the outputs**: every other recorded group the twin can predict in its mode (the
  load cell and the hydro wrench clamped, the IMU free; ``--free``, or free when the
  recording has an IMU and no load cell), up to the input's last sample.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import SensorsConfig, TwinConfig
from fishtail_twin.core.drive import Drive
from fishtail_twin.core.identify import Channel, noise_std
from fishtail_twin.errors import InputError
from fishtail_twin.robot.recording import Recording

__all__ = ["INPUTS", "Setup", "setup", "channels"]

#: ``--input`` choices.
INPUTS = ("auto", "pressure", "command")


@dataclass(frozen=True)
class Setup:
    """How the twin re-runs a recording.

    Attributes:
        recording: the bag's groups.
        drive: the input on the twin's axis.
        origin_ns: the stamp of the twin's t = 0.
        duration_s: how long the twin runs (to the last output sample within the input).
        outputs: the groups it predicts.
        raw: those read from the twin's ground-truth topics (no sensor model).
        free: the free-swimming fish.
        notes: what the user should know (groups left out and why, a clipped input).
    """

    recording: Recording
    drive: Drive
    origin_ns: int
    duration_s: float
    outputs: tuple[str, ...]
    raw: frozenset[str]
    free: bool
    notes: tuple[str, ...] = ()

    def times(self, group: str) -> np.ndarray:
        """A group's sample times on the twin's axis, s."""
        return (self.recording.series[group].t_ns - self.origin_ns) * 1e-9


def setup(
    recording: Recording,
    cfg: TwinConfig,
    sensors: SensorsConfig,
    input_kind: str = "auto",
    free: bool | None = None,
    prefer_command: bool = False,
) -> Setup:
    """The input, time axis and outputs of a recording (see the module docstring).

    Raises:
        InputError: no input (pressure or command) in the recording, the input asked for
            missing, no output to compare, or outputs that do not overlap the input.
    """
    series = recording.series
    if input_kind not in INPUTS:
        raise InputError(f"--input must be one of {list(INPUTS)}, got {input_kind!r}")
    kind = input_kind
    if kind == "auto":
        want = ("command", "pressure") if prefer_command else ("pressure", "command")
        kind = next((k for k in want if k in series), "")
    if not kind or kind not in series:
        what = "a pressure or a pump command" if not kind else f"the {kind}"
        raise InputError(
            f"{recording.path}: holds no {what} to drive the twin with (FluidPressure; "
            f"found {', '.join(f'{s.group} on {s.topic}' for s in series.values()) or 'none'}"
            "); name it with --map pressure=TOPIC or --map command=TOPIC"
        )
    if free is None:
        free = "imu" in series and "wrench" not in series and "hydro_wrench" not in series
    dt_ns = int(round(cfg.chain.dt_s * 1e9))
    src = series[kind]
    origin = int(src.t_ns[0]) - dt_ns
    t_in = (src.t_ns - origin) * 1e-9
    values = src.values[:, 0].copy()
    if not src.raw:
        spec = sensors.specs()[kind]
        t_in = t_in - spec.latency_s
        values -= getattr(spec, "bias_pa", 0.0)
    drive = Drive(kind, t_in, values)
    outputs, notes = [], []
    for group in series:
        if group == kind or (kind == "pressure" and group == "command"):
            continue
        if group == "imu" and not free:
            notes.append(
                "not compared: imu (the clamped fish does not move; --free for a free run)"
            )
            continue
        if group in ("wrench", "hydro_wrench") and free:
            notes.append(f"not compared: {group} (the free fish has no clamp)")
            continue
        outputs.append(group)
    if not outputs:
        raise InputError(
            f"{recording.path}: nothing to compare the twin with besides its input {kind} "
            f"({src.topic}): no joint states, load cell, hydro wrench or IMU"
        )
    t_end = float(t_in[-1])
    last = max(float((series[g].t_ns[-1] - origin) * 1e-9) for g in outputs)
    first = min(float((series[g].t_ns[0] - origin) * 1e-9) for g in outputs)
    if last <= 0.0 or first >= t_end:
        a, b = recording.span_ns([kind])
        c, d = recording.span_ns(outputs)
        raise InputError(
            f"{recording.path}: the outputs ({c * 1e-9:.3f}..{d * 1e-9:.3f} s) do not "
            f"overlap the input {kind} ({a * 1e-9:.3f}..{b * 1e-9:.3f} s)"
        )
    duration = min(last, t_end)
    rated = cfg.chain.rated_pressure_pa
    if kind == "pressure" and float(np.max(np.abs(values))) > rated:
        notes.append(
            f"the measured pressure exceeds the chain's rated {rated:g} Pa (at "
            f"{float(np.max(np.abs(values))):.6g} Pa): the twin holds the torque there"
        )
    raw = frozenset(g for g in outputs if series[g].raw)
    return Setup(recording, drive, origin, duration, tuple(outputs), raw, free, tuple(notes))


def channels(s: Setup, skip_s: float = 0.0, names: Sequence[str] | None = None) -> list:
    """The compared channels of the outputs (``names``: ``group.channel`` to keep, default
    each group's compared ones), their samples within (``skip_s``, duration] and their
    noise levels estimated from the data (:func:`fishtail_twin.core.identify.noise_std`,
    floored at 1e-9 of the channel's range)."""
    out: list[Channel] = []
    for group in s.outputs:
        ser = s.recording.series[group]
        t = s.times(group)
        window = (t > skip_s + 1e-12) & (t <= s.duration_s + 1e-9)
        keep = ser.compared()
        for i, ch in enumerate(ser.channels):
            name = group if len(ser.channels) == 1 else f"{group}.{ch}"
            if (names is None and ch not in keep) or (names is not None and name not in names):
                continue
            y = ser.values[window, i]
            ok = np.isfinite(y)
            if ok.sum() < 2:
                continue
            y, tt = y[ok], t[window][ok]
            span = float(np.ptp(y)) if y.size else 0.0
            sigma = max(noise_std(y), 1e-9 * span, 1e-300)
            out.append(Channel(name, tt, y, sigma, group, i))
    if names is not None:
        missing = sorted(set(names) - {c.name for c in out})
        if missing:
            known = sorted(
                (g if len(s.recording.series[g].channels) == 1 else f"{g}.{c}")
                for g in s.outputs
                for c in s.recording.series[g].channels
            )
            raise InputError(f"no channel {missing[0]} to compare; the recording has {known}")
    return out
