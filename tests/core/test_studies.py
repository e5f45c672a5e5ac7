"""Study definitions (no runs): mesh scaling keeps the mesh valid, the time-step study keeps
the wake's age span, every study goes coarse to fine."""

import pytest

from fishtail_twin.core.hydro.fish_geometry import fish_mesh
from fishtail_twin.core.studies import STUDIES, scale_mesh, study_cases


@pytest.mark.parametrize("factor", [0.5, 0.75, 1.0, 1.5, 2.0])
def test_scale_mesh_builds_and_scales_every_count(cfg, factor):
    h = scale_mesh(cfg, factor).hydro
    m = fish_mesh(scale_mesh(cfg, factor).robot, h).mesh  # raises on an invalid mesh
    assert m.thin.sum() == h.fin_panels_chordwise * h.fin_panels_spanwise
    if factor > 1:
        assert m.n_panels > fish_mesh(cfg.robot, cfg.hydro).mesh.n_panels


def test_scale_one_is_the_default_mesh(cfg):
    assert scale_mesh(cfg, 1.0).hydro == cfg.hydro


def test_steps_study_keeps_the_wake_age_span(cfg):
    for _, n, c, _ in study_cases(cfg, "steps"):
        span = c.hydro.wake_max_rows * c.chain.dt_s
        assert span == pytest.approx(cfg.hydro.wake_max_rows * cfg.chain.dt_s, rel=0.05), n


@pytest.mark.parametrize("study", STUDIES)
def test_studies_go_in_increasing_order(cfg, study):
    values = [v for _, v, _, _ in study_cases(cfg, study)]
    assert values == sorted(values) and len(values) >= 3
