"""``compare``: two recordings, or a recording and the twin re-run on its input, channel
by channel.

**Alignment.** ``stamps``: both on their own stamps (the same clock: two recordings of
one twin, or a robot and a twin that follows it); ``start``: each from its first stamp;
``input``: the second shifted by the lag that maximises the cross-correlation of the two
inputs (pressure, else command), sampled on a common grid and refined to a fraction of a
sample by a parabola through the peak. Against ``--twin`` the twin runs on the
recording's own time axis (:mod:`.predict`). Only the overlap of the two is compared;
recordings that do not overlap are refused.

**Metrics** per channel, the second (or the twin) minus the first, interpolated onto the
first's samples: the RMS and the peak of the error; the phase lag at the first's
dominant frequency f0 (the largest peak of its spectrum, mean removed, zero-padded 8x):
both are fitted with a + b cos(2 pi f0 t) + c sin(2 pi f0 t) by least squares and
lag = (phi_1 - phi_2) / (2 pi f0) wrapped to half a period: positive when the second
lags the first. A channel without an oscillation (amplitude below 1e-9 of its mean
square) has no phase lag.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fishtail_twin.errors import InputError
from fishtail_twin.robot.recording import Recording

__all__ = ["ALIGNMENTS", "Compared", "align_offset", "channel_metrics", "phase_lag", "channels_of"]

#: ``--align`` choices.
ALIGNMENTS = ("stamps", "start", "input")

Series2 = dict[str, tuple[np.ndarray, np.ndarray]]


@dataclass
class Compared:
    """The compared channels: the first's and the second's samples (t in s on the first's
    axis), and the metrics."""

    first: Series2
    second: Series2
    metrics: dict[str, dict]
    offset_s: float
    window_s: tuple[float, float]


def channels_of(rec: Recording, groups: Sequence[str], origin_ns: int) -> Series2:
    """{``group.channel``: (t s from ``origin_ns``, y)} of the compared channels."""
    out: Series2 = {}
    for g in groups:
        s = rec.series[g]
        t = (s.t_ns - origin_ns) * 1e-9
        for ch in s.compared():
            name = g if len(s.channels) == 1 else f"{g}.{ch}"
            y = s.channel(ch)
            ok = np.isfinite(y)
            out[name] = (t[ok], y[ok])
    return out


def _input(rec: Recording) -> str | None:
    return next((g for g in ("pressure", "command") if g in rec.series), None)


def align_offset(a: Recording, b: Recording, mode: str) -> int:
    """ns to add to ``b``'s stamps to put it on ``a``'s clock (see the module docstring).

    Raises:
        InputError: an unknown mode, or ``input`` without an input in both.
    """
    if mode == "stamps":
        return 0
    if mode == "start":
        return a.span_ns()[0] - b.span_ns()[0]
    if mode != "input":
        raise InputError(f"--align must be one of {list(ALIGNMENTS)}, got {mode!r}")
    ga, gb = _input(a), _input(b)
    if ga is None or gb is None or ga != gb:
        raise InputError(
            "--align input needs the same input (pressure or command) in both recordings"
        )
    sa, sb = a.series[ga], b.series[gb]
    dt = float(np.median(np.diff(sa.t_ns))) if len(sa.t_ns) > 1 else 1e7
    ta = (sa.t_ns - sa.t_ns[0]).astype(float)
    tb = (sb.t_ns - sb.t_ns[0]).astype(float)
    grid_a = np.arange(0.0, ta[-1] + 0.5 * dt, dt)
    grid_b = np.arange(0.0, tb[-1] + 0.5 * dt, dt)
    ya = np.interp(grid_a, ta, sa.values[:, 0])
    yb = np.interp(grid_b, tb, sb.values[:, 0])
    ya, yb = ya - ya.mean(), yb - yb.mean()
    corr = np.correlate(ya, yb, mode="full")  # index k: b shifted by k - (len(yb) - 1)
    k = int(np.argmax(corr))
    frac = 0.0
    if 0 < k < len(corr) - 1:
        y0, y1, y2 = corr[k - 1], corr[k], corr[k + 1]
        denom = y0 - 2.0 * y1 + y2
        frac = 0.5 * (y0 - y2) / denom if denom != 0 else 0.0
    shift = (k - (len(yb) - 1) + frac) * dt
    return int(round(sa.t_ns[0] - sb.t_ns[0] + shift))


def _fourier(t: np.ndarray, y: np.ndarray, f0: float) -> tuple[float, float]:
    """(amplitude, phase) of y ~ a + A cos(2 pi f0 t + phi), least squares."""
    w = 2.0 * math.pi * f0
    basis = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    (_, c, s), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return float(math.hypot(c, s)), float(math.atan2(-s, c))


def phase_lag(t: np.ndarray, y1: np.ndarray, y2: np.ndarray) -> tuple[float | None, float | None]:
    """(f0 Hz, lag s) of ``y2`` behind ``y1`` at ``y1``'s dominant frequency, or Nones."""
    if t.size < 8:
        return None, None
    dt = float(np.median(np.diff(t)))
    grid = np.arange(t[0], t[-1], dt)
    if grid.size < 8:
        return None, None
    yg = np.interp(grid, t, y1)
    yg = yg - yg.mean()
    if not float(yg @ yg) > 1e-18 * grid.size:
        return None, None
    n = 8 * grid.size
    spec = np.abs(np.fft.rfft(yg, n))
    freqs = np.fft.rfftfreq(n, dt)
    spec[0] = 0.0
    f0 = float(freqs[int(np.argmax(spec))])
    if f0 <= 0.0:
        return None, None
    a1, p1 = _fourier(t, y1, f0)
    a2, p2 = _fourier(t, y2, f0)
    if a1 <= 1e-9 * math.sqrt(float(np.mean(y1**2)) + 1e-300) or a2 == 0.0:
        return f0, None
    d = (p1 - p2 + math.pi) % (2.0 * math.pi) - math.pi
    return f0, d / (2.0 * math.pi * f0)


def channel_metrics(first: Series2, second: Series2, window: tuple[float, float]) -> dict:
    """The metrics of every channel both hold, over ``window`` (s on the first's axis)."""
    lo, hi = window
    out = {}
    for name, (t1, y1) in first.items():
        if name not in second:
            continue
        t2, y2 = second[name]
        w = (t1 >= lo - 1e-9) & (t1 <= hi + 1e-9)
        if w.sum() < 2:
            continue
        t, y = t1[w], y1[w]
        other = np.interp(t, t2, y2)
        e = other - y
        f0, lag = phase_lag(t, y, other)
        ref = float(np.sqrt(np.mean((y - y.mean()) ** 2)))
        rms = float(np.sqrt(np.mean(e**2)))
        out[name] = {
            "rms_error": rms,
            "peak_error": float(np.max(np.abs(e))),
            "phase_lag_s": lag,
            "phase_lag_deg": None if lag is None or f0 is None else 360.0 * f0 * lag,
            "frequency_hz": f0,
            "rms_reference": ref,
            "relative_rms_error": rms / ref if ref > 0 else None,
            "samples": int(w.sum()),
        }
    return out


def _select(names: Sequence[str] | None, rec: Recording, groups: Sequence[str]) -> list[str]:
    """The groups of ``groups`` named by ``--topics`` (a group name or its topic)."""
    if not names:
        return list(groups)
    by_topic = {rec.series[g].topic: g for g in groups}
    out = []
    for n in names:
        g = n if n in groups else by_topic.get(n if n.startswith("/") else "/" + n)
        if g is None:
            have = ", ".join(f"{g} ({rec.series[g].topic})" for g in groups)
            raise InputError(f"--topics {n}: not compared; the recordings share {have or 'none'}")
        out.append(g)
    return out


def compare_two(
    a: Recording, b: Recording, align: str = "stamps", names: Sequence[str] | None = None
) -> Compared:
    """``b`` against ``a`` on ``a``'s clock (see the module docstring).

    Raises:
        InputError: no group in common, or no overlap in time.
    """
    common = [g for g in a.series if g in b.series]
    if not common:
        raise InputError(
            f"{a.path} and {b.path} have no measurement in common ({sorted(a.series)} vs "
            f"{sorted(b.series)}); name the topics with --map / --map2"
        )
    groups = _select(names, a, common)
    offset = align_offset(a, b, align)
    lo_a, hi_a = a.span_ns(groups)
    lo_b, hi_b = (v + offset for v in b.span_ns(groups))
    lo, hi = max(lo_a, lo_b), min(hi_a, hi_b)
    if hi <= lo:
        how = "" if align != "stamps" else "; align them with --align start or --align input"
        raise InputError(
            f"the recordings do not overlap in time: {a.path} spans {lo_a * 1e-9:.3f}.."
            f"{hi_a * 1e-9:.3f} s, {b.path} {lo_b * 1e-9:.3f}..{hi_b * 1e-9:.3f} s{how}"
        )
    first = channels_of(a, groups, lo_a)
    second = channels_of(b, groups, lo_a - offset)
    window = ((lo - lo_a) * 1e-9, (hi - lo_a) * 1e-9)
    return Compared(first, second, channel_metrics(first, second, window), offset * 1e-9, window)


def compare_twin(
    rec: Recording,
    cfg,
    sensors,
    input_kind: str = "auto",
    free: bool | None = None,
    water: str | None = None,
    skip_s: float = 0.0,
    names: Sequence[str] | None = None,
) -> Compared:
    """The twin re-run on ``rec``'s input against ``rec`` (the twin's config ``cfg``)."""
    from fishtail_twin.core.drive import predict
    from fishtail_twin.robot.predict import setup

    su = setup(rec, cfg, sensors, input_kind, free)
    groups = _select(names, rec, su.outputs)
    pred = predict(cfg, sensors, su.drive, su.duration_s, groups, water, su.free, su.raw)
    first = channels_of(rec, groups, su.origin_ns)
    second: Series2 = {}
    for g in groups:
        t, y = pred.series[g]
        s = rec.series[g]
        for ch in s.compared():
            name = g if len(s.channels) == 1 else f"{g}.{ch}"
            second[name] = (t, y[:, s.channels.index(ch)])
    window = (skip_s, su.duration_s)
    return Compared(first, second, channel_metrics(first, second, window), 0.0, window)
