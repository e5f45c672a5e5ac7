"""A fit's outputs: the summary (``--json``), the fitted params directory, the plot.

``fit_summary`` is the ``--json`` object: ``params`` (KEY -> value; a factor for a
``KEY*``), ``std_error``, ``rms_before`` / ``rms_after`` (channel -> RMS of measured
minus twin, SI), ``config_dir`` (the fitted params directory), and more: the standard
errors' parts (``std_error_white``: white residuals; ``std_error_input_noise``: the
measured input's noise), the start values, the correlation matrix, the noise levels, the
reduced chi-square, the input and outputs, the run counts and time, notes.

The params directory is a copy of the ``--config`` directory whose changed files are
rewritten with the fitted values (their comments then give way to a header naming the
fit), so ``simulate --config DIR`` and ``launch --config DIR`` run the fitted twin.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from fishtail_twin.config import CONFIG_FILES, TwinConfig, write_params_file
from fishtail_twin.core.sweep import config_from_spec
from fishtail_twin.errors import InputError
from fishtail_twin.robot.fit import FitResult

__all__ = ["fit_summary", "write_params_dir", "write_fit_plot", "finite"]


def finite(v: Any) -> Any:
    """A JSON-ready float (None for NaN or inf), lists and dicts element by element."""
    if isinstance(v, dict):
        return {k: finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [finite(x) for x in v]
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v


def fit_summary(result: FitResult, bag: str, water: str, config_dir: str | None) -> dict:
    """The ``--json`` object of a fit (see the module docstring)."""
    keys = result.keys
    st = result.stats
    su = result.setup
    rec = su.recording
    return finite(
        {
            "params": dict(zip(keys, result.values.tolist(), strict=True)),
            "std_error": dict(zip(keys, st.std_error.tolist(), strict=True)) if st else None,
            "std_error_white": _se(keys, st.covariance_white) if st else None,
            "std_error_input_noise": (
                _se(keys, st.covariance_input) if st and st.covariance_input is not None else None
            ),
            "rms_before": result.rms_before,
            "rms_after": result.rms_after,
            "config_dir": config_dir,
            "start": dict(zip(keys, result.start.tolist(), strict=True)),
            "correlation": {"keys": keys, "matrix": st.correlation.tolist()} if st else None,
            "chi2_reduced": st.chi2_reduced if st else None,
            "noise": result.noise,
            "bag": bag,
            "water": water,
            "free": su.free,
            "input": {"kind": su.drive.kind, "topic": rec.series[su.drive.kind].topic},
            "outputs": {g: rec.series[g].topic for g in su.outputs},
            "duration_s": su.duration_s,
            "runs": result.runs,
            "cached_runs": result.cached_runs,
            "evaluations": result.evaluations,
            "jacobians": result.jacobians,
            "wall_time_s": result.wall_time_s,
            "message": result.message,
            "success": result.success,
            "interrupted": result.interrupted,
            "notes": result.notes,
        }
    )


def _se(keys: list[str], cov: np.ndarray) -> dict[str, float]:
    return dict(zip(keys, np.sqrt(np.maximum(np.diag(cov), 0.0)).tolist(), strict=True))


def write_params_dir(result: FitResult, base_dir: str, out: Path, bag: str) -> Path:
    """Write the fitted params directory ``out`` (see the module docstring)."""
    cfg: TwinConfig = config_from_spec({"config": result.config_after})
    try:
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        for f in Path(base_dir).glob("*.yaml"):
            shutil.copy(f, out / f.name)
    except OSError as exc:
        raise InputError(f"{out}: cannot write the fitted params ({exc.strerror})") from None
    changed = {p.axis.section for p in result.params}
    lines = [f"{p.key} = {v:.8g}" for p, v in zip(result.params, result.values, strict=True)]
    header = "\n".join([f"fitted by fishtail-twin fit to {bag}:", *lines])
    for name in sorted(changed):
        fname, node, _ = CONFIG_FILES[name]
        write_params_file(getattr(cfg, name), out / fname, node, header=header)
    return out


def write_fit_plot(result: FitResult, path: Path, title: str) -> Path:
    """Measured, twin before and twin after, one panel per fitted channel."""
    from fishtail_twin.plots_robot import plot_channels

    names = [c.name for c in result.channels]
    measured = {c.name: (c.t, c.y) for c in result.channels}

    def curves(pred: dict) -> dict:
        out = {}
        for c in result.channels:
            t, y = pred[c.group]
            out[c.name] = (t, y[:, c.index])
        return out

    return plot_channels(
        path,
        names,
        measured,
        [
            ("twin before", curves(result.before), "C0--"),
            ("twin after", curves(result.after), "C3-"),
        ],
        title,
    )
