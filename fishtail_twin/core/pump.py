"""Hydraulic pump: pressure command generator with a start-up ramp and a first-order lag.

Model (all SI, pressure in Pa, time in s):

* Command, harmonic mode::

      c(t) = clamp( r(theta) * [ bias + A * w(theta + phi) ] )

  with the cycle phase ``theta`` integrated as d(theta)/dt = 2 pi f, so that changing
  ``f`` (or ``A``) while running never makes the phase jump (phase continuity). ``w`` is
  the unit waveform: ``sin``, ``square`` = sign(sin), or ``trapezoid`` (a triangle wave
  clipped so that going from -1 to +1 takes ``trapezoid_rise_fraction`` of a period; 0 is
  the square, 0.5 the triangle). ``r`` is the smooth start-up ramp
  r = (1 - cos(pi s)) / 2 for s = theta / (2 pi ramp_cycles) < 1, else 1 (C1-continuous).
* Command, direct mode: the last accepted external command, held (zero-order hold).
* ``clamp`` limits the command to [-rated, +rated]; the sign of p only says which side's
  chambers are filled (p > 0: left, +y; see :class:`~fishtail_twin.config.PumpConfig`).
* Output: first-order hydraulic lag tau dp/dt = c(t) - p. Each step integrates it exactly
  for a command linear in time over the step (exponential integrator): with
  e = exp(-h/tau)::

      p1 = e p0 + (1 - e) c0 + (c1 - c0) [1 - (tau/h)(1 - e)]

  tau = 0 is the ideal pump, p = c.

A NaN or infinite command is rejected, counted in ``PumpState.rejected`` and leaves the state
unchanged; a finite command outside the rated range is clamped and counted in ``clamped``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from fishtail_twin.config import PumpConfig
from fishtail_twin.errors import ConfigError, InputError

__all__ = ["Pump", "PumpState", "waveform"]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class PumpState:
    """Plain, restorable pump state.

    Attributes:
        t: time, s.
        theta: integrated cycle phase, rad (excludes the constant offset ``phase_rad``).
        command_pa: command c(t) before the lag, Pa.
        pressure_pa: output pressure p(t) after the lag, Pa.
        direct_command_pa: held external command (direct mode), Pa.
        rejected: number of non-finite commands rejected so far.
        clamped: number of commands clamped to the rated range so far.
    """

    t: float = 0.0
    theta: float = 0.0
    command_pa: float = 0.0
    pressure_pa: float = 0.0
    direct_command_pa: float = 0.0
    rejected: int = 0
    clamped: int = 0


def waveform(kind: str, arg: float, rise_fraction: float = 0.1) -> float:
    """Unit waveform in [-1, 1] at phase ``arg`` (rad); zero crossings at 0 and pi."""
    if kind == "sine":
        return math.sin(arg)
    if kind == "square":
        s = math.sin(arg)
        return 0.0 if s == 0.0 else math.copysign(1.0, s)
    if kind == "trapezoid":
        u = (arg / TWO_PI) % 1.0
        tri = 4.0 * u if u < 0.25 else (2.0 - 4.0 * u if u < 0.75 else 4.0 * u - 4.0)
        if rise_fraction <= 0.0:
            return 0.0 if tri == 0.0 else math.copysign(1.0, tri)
        return max(-1.0, min(1.0, tri / (2.0 * rise_fraction)))
    raise ValueError(f"unknown waveform {kind!r}")


class Pump:
    """Pressure source of the twin.

    Args:
        cfg: pump parameters (``msgs_config/pump.yaml``).
        state: state to resume from (default: at rest at t = 0).
    """

    def __init__(self, cfg: PumpConfig, state: PumpState | None = None):
        self.cfg = cfg
        self.state = state if state is not None else PumpState()

    # ------------------------------------------------------------------ parameters
    def set_parameters(self, **changes: Any) -> PumpConfig:
        """Change parameters while running (phase-continuous). Returns the new config.

        Raises:
            ConfigError: for an unknown name or a bad value; the pump is then unchanged.
        """
        known = {f.name for f in dataclasses.fields(PumpConfig)}
        for name in changes:
            if name not in known:
                raise ConfigError(
                    f"unknown pump parameter; expected one of {sorted(known)}", key=name
                )
        new = dataclasses.replace(self.cfg, **changes)  # __post_init__ validates
        if new.mode == "direct" and self.cfg.mode != "direct":
            # Hold the current command so that switching modes does not jump.
            self.state = dataclasses.replace(self.state, direct_command_pa=self.state.command_pa)
        self.cfg = new
        return new

    def command(self, pressure_pa: float) -> bool:
        """Set the external command (used in direct mode). Returns False if rejected."""
        value = float(pressure_pa)
        if not math.isfinite(value):
            self.state = dataclasses.replace(self.state, rejected=self.state.rejected + 1)
            return False
        clamped = self._clamp(value)
        self.state = dataclasses.replace(
            self.state,
            direct_command_pa=clamped,
            clamped=self.state.clamped + (clamped != value),
        )
        return True

    # ------------------------------------------------------------------ evaluation
    def _clamp(self, value: float) -> float:
        rated = self.cfg.rated_pressure_pa
        return max(-rated, min(rated, value))

    def ramp(self, theta: float) -> float:
        """Start-up ramp factor r(theta) in [0, 1]."""
        if self.cfg.ramp_cycles <= 0.0:
            return 1.0
        s = theta / (TWO_PI * self.cfg.ramp_cycles)
        return 1.0 if s >= 1.0 else 0.5 * (1.0 - math.cos(math.pi * max(s, 0.0)))

    def _command_at(self, theta: float, direct: float) -> float:
        c = self.cfg
        if c.mode == "direct":
            return direct
        w = waveform(c.waveform, theta + c.phase_rad, c.trapezoid_rise_fraction)
        return self._clamp(self.ramp(theta) * (c.bias_pa + c.amplitude_pa * w))

    # ------------------------------------------------------------------ stepping
    def step(self, dt: float) -> float:
        """Advance by ``dt`` seconds; returns the output pressure at the new time, Pa."""
        if not (math.isfinite(dt) and dt >= 0.0):
            raise InputError(f"pump time step must be finite and >= 0, got {dt!r}")
        s = self.state
        if dt == 0.0:
            return s.pressure_pa
        theta1 = s.theta + TWO_PI * self.cfg.frequency_hz * dt
        c0 = s.command_pa
        c1 = self._command_at(theta1, s.direct_command_pa)
        tau = self.cfg.lag_time_constant_s
        if tau <= 0.0:
            p1 = c1
        else:
            e = math.exp(-dt / tau)
            p1 = e * s.pressure_pa + (1.0 - e) * c0 + (c1 - c0) * (1.0 - (tau / dt) * (1.0 - e))
        self.state = dataclasses.replace(s, t=s.t + dt, theta=theta1, command_pa=c1, pressure_pa=p1)
        return p1

    def advance_to(self, t: float) -> float:
        """Advance to absolute time ``t`` (>= the current time); returns the pressure, Pa."""
        if t < self.state.t - 1e-12:
            raise InputError(f"pump time cannot go back: at {self.state.t} s, asked {t} s")
        return self.step(max(0.0, t - self.state.t))
