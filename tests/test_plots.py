"""Fig. 10 (the wake) reads at a glance: one colour scale with its colour bar, the same
limits for every case, zoomed on the fin and the wake.

Before: no colour bar, each panel scaled on its own, the whole 0.42 m fish drawn to show a
wake a few cm long (mostly empty axes). These tests inspect the Figure object that
``plots.wake_figure`` builds (nothing is drawn to a file).
"""

from __future__ import annotations

import numpy as np

from fishtail_twin import plots


def _quad(x0, x1, y, z0, z1):
    return np.array([[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]])


def _case(label, amplitude):
    """A box 'fish' from x = -0.17 (trailing edge) to the nose at +0.25 m, and a wake."""
    body = np.array([_quad(x, x + 0.02, 0.0, -0.03, 0.03) for x in np.arange(-0.17, 0.25, 0.02)])
    wake = np.array([_quad(-0.17 - 0.003 * (k + 1), -0.17 - 0.003 * k, 0.0, -0.03, 0.03)
                     for k in range(10)])  # fmt: skip
    wake[..., 1] += amplitude * np.sin(np.arange(10))[:, None]
    mu = amplitude * np.cos(np.arange(10))
    return label, body, wake, mu


def test_wake_figure_has_one_colour_scale_and_bar_and_shared_limits():
    fig = plots.wake_figure([_case("50 kPa", 0.002), _case("300 kPa", 0.02)])
    bars = [ax for ax in fig.axes if "doublet strength" in ax.get_ylabel()]
    assert len(bars) == 1  # one colour bar for the whole figure
    views = [ax for ax in fig.axes if ax not in bars]
    norms = {(c.norm.vmin, c.norm.vmax) for ax in views for c in ax.collections}
    assert norms == {(-0.02, 0.02)}  # symmetric, shared by both cases
    assert len(views) == 4
    assert len({ax.get_xlim() for ax in views}) == 1
    assert len({ax.get_ylim() for ax in views[0::2]}) == 1  # top views alike
    assert len({ax.get_ylim() for ax in views[1::2]}) == 1  # side views alike
    x0, x1 = views[0].get_xlim()  # mm
    assert x0 < -200 and -170 < x1 < 0  # the wake and the fin, not the fore body
    plots.plt.close(fig)
