"""The fish as a rigid body: volume, areas and the neutral fore body come from the section
profiles (the panel mesh is too coarse for them), and robot.yaml / swim.yaml hold them."""

import math

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import link_inertia
from fishtail_twin.core.hydro.fish_geometry import fish_mesh
from fishtail_twin.core.studies import scale_mesh
from fishtail_twin.core.swim.body import (
    body_geometry,
    elliptic_slices,
    hoerner_form_factor,
    loft_area,
    neutral_fore_body,
)


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def geometry(cfg):
    return body_geometry(cfg.robot)


def _cosine(a, b, n=800):
    return a + (b - a) * 0.5 * (1 - np.cos(np.pi * np.arange(n + 1) / n))


def test_loft_area_of_a_sphere_and_a_prolate_spheroid():
    r = 0.1
    x = _cosine(-r, r)
    d = 2 * np.sqrt(np.maximum(r * r - x * x, 0.0))
    np.testing.assert_allclose(loft_area(x, d, d, 256), 4 * math.pi * r * r, rtol=2e-4)
    a, b = 0.2, 0.05  # S = 2 pi b^2 (1 + a / (b e) asin e), e = sqrt(1 - b^2 / a^2)
    x = _cosine(-a, a)
    d = 2 * b * np.sqrt(np.maximum(1 - (x / a) ** 2, 0.0))
    e = math.sqrt(1 - b * b / (a * a))
    exact = 2 * math.pi * b * b * (1 + a / (b * e) * math.asin(e))
    np.testing.assert_allclose(loft_area(x, d, d, 256), exact, rtol=2e-4)


def _mesh_volume(cfg, scale):
    """Volume enclosed by the closed body's panels (divergence theorem over triangles)."""
    c = scale_mesh(cfg, scale)
    mesh = fish_mesh(c.robot, c.hydro).mesh
    corners = mesh.corners()[mesh.thick]
    a, b, cc, d = (corners[:, k] for k in range(4))
    vol = np.einsum("ij,ij->i", a, np.cross(b, cc)) + np.einsum("ij,ij->i", a, np.cross(cc, d))
    return float(vol.sum()) / 6.0


def test_volume_is_the_shapes_and_the_coarse_mesh_holds_about_ten_percent_less(cfg, geometry):
    v1, v3, v6 = (_mesh_volume(cfg, f) for f in (1, 3, 6))
    # inscribed polyhedra converge from below at second order: Richardson from 3x and 6x
    extrapolated = v6 + (v6 - v3) / 3.0
    np.testing.assert_allclose(extrapolated, geometry.closed_volume_m3, rtol=1e-3)
    # the default mesh (6 fore-body rings) holds 10.6 % less than the closed shape
    assert 0.09 < 1.0 - v1 / geometry.closed_volume_m3 < 0.12


def test_areas_and_length_of_the_default_fish(cfg, geometry):
    assert geometry.length_m == pytest.approx(0.42)
    assert geometry.volume_m3 == pytest.approx(9.012e-4, rel=1e-3)
    # lateral profile: the quadrature weights sum to the projected area
    assert geometry.lateral_weight_m2.sum() == pytest.approx(geometry.lateral_area_m2)
    # the fore body's projection alone lies between its bounding rectangle and an ellipse
    r = cfg.robot
    assert 0.5 * r.fore_body_length_m * r.fore_body_height_m < geometry.lateral_area_m2
    assert 0.05 < geometry.wetted_area_m2 < 0.1  # measured 0.0716 m^2


def test_robot_yaml_fore_body_makes_the_fish_neutrally_buoyant(cfg, geometry):
    fb = neutral_fore_body(cfg.robot, geometry)
    r = cfg.robot
    np.testing.assert_allclose(r.fore_body_mass_kg, fb.mass_kg, rtol=1e-4)
    np.testing.assert_allclose(r.fore_body_com_x_m, fb.com_x_m, rtol=1e-4)
    np.testing.assert_allclose(r.fore_body_inertia_kg_m2, fb.inertia_kg_m2, rtol=1e-4)
    total = r.fore_body_mass_kg + link_inertia(r).mass.sum()
    np.testing.assert_allclose(total, r.water_density_kg_m3 * geometry.volume_m3, rtol=1e-4)


def test_elliptic_slices_give_the_ellipsoids_volume_centroid_and_inertia():
    # ellipsoid with semi-axes a (x), b (y), c (z), centred at x0: V = 4/3 pi a b c,
    # I_z = m (a^2 + b^2) / 5 about its centre (unit density: m = V)
    a, b, c, x0 = 0.12, 0.035, 0.05, 0.1
    t, w = np.polynomial.legendre.leggauss(64)
    x = x0 + a * t
    s = np.sqrt(1 - t * t)
    vol, xc, inertia = elliptic_slices(x, 2 * b * s, 2 * c * s, a * w)
    np.testing.assert_allclose(vol, 4 / 3 * math.pi * a * b * c, rtol=1e-6)
    np.testing.assert_allclose(xc, x0, rtol=1e-9)
    np.testing.assert_allclose(inertia, vol * (a * a + b * b) / 5, rtol=1e-6)


def test_swim_yaml_form_factor_is_hoerners_for_the_geometry(cfg, geometry):
    ff = hoerner_form_factor(geometry.equivalent_diameter_m / geometry.length_m)
    assert cfg.swim.form_factor == pytest.approx(ff, abs=0.005)
