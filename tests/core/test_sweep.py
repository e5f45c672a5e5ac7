"""Sweep cases as pure data: the --set grammar, grid and zip expansion, validation with the
config's own checks, case keys, and the case function (no Dask here)."""

import copy
import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.scenario import Case
from fishtail_twin.core.sweep import (
    RESULT_KEYS,
    Axis,
    case_key,
    code_version,
    config_from_spec,
    expand_cases,
    fit_parabola,
    parse_list,
    parse_set,
    run_spec,
    spec_from_config,
)
from fishtail_twin.errors import InputError

RUN = Case(cycles=3, water="standin")


def test_parse_list_forms():
    assert parse_list("0,150000,300000", "--pressures") == [0.0, 150e3, 300e3]
    assert parse_list("0:300000:50000", "--pressures") == pytest.approx(
        [0, 50e3, 100e3, 150e3, 200e3, 250e3, 300e3]
    )
    assert parse_list("0.5:1.5:0.25", "--frequencies") == pytest.approx([0.5, 0.75, 1.0, 1.25, 1.5])
    # decimal steps: the values are the ones typed, not 1.2000000000000002
    assert parse_list("0.8:1.2:0.1", "x") == [0.8, 0.9, 1.0, 1.1, 1.2]


@pytest.mark.parametrize("bad", ["", "a,b", "1:2", "3:1:1", "0:1:0", "nan", "0:inf:1"])
def test_parse_list_rejects(bad):
    with pytest.raises(InputError, match="--pressures"):
        parse_list(bad, "--pressures")


def test_parse_set_forms():
    a = parse_set("hydro.free_stream_speed_m_s=0,0.05,0.1")
    assert (a.key, a.values, a.index, a.scale) == (
        "hydro.free_stream_speed_m_s",
        (0, 0.05, 0.1),
        None,
        False,
    )
    assert a.name == "hydro.free_stream_speed_m_s" and a.section == "hydro"
    assert parse_set("hydro.wake_max_rows=15:60:15").values == (15, 30, 45, 60)  # ints stay ints
    assert parse_set("hydro.model=panel,standin").values == ("panel", "standin")
    assert parse_set("hydro.free_wake=true,false").values == (True, False)
    e = parse_set("chain.stiffness_nm_per_rad[2]=0.3,0.4")
    assert (e.index, e.name) == (2, "chain.stiffness_nm_per_rad[2]")
    s = parse_set("chain.stiffness_nm_per_rad*=0.8:1.2:0.2")
    assert s.scale and s.values == (0.8, 1.0, 1.2) and s.name == "chain.stiffness_nm_per_rad*"
    assert parse_set("topics.pressure.depth=5").path == ("pressure", "depth")


@pytest.mark.parametrize(
    "text,words",
    [
        ("chain", "expected section.key=VALUES"),
        ("stiffness=1", "expected section.key=VALUES"),
        ("chain.dt_s=", "comma-separated values"),
        ("chain.dt_s=0.01,,0.02", "comma-separated values"),
        ("chain.stiffness_nm_per_rad*=a,b", "expected 'a,b,c'"),
    ],
)
def test_parse_set_rejects(text, words):
    with pytest.raises(InputError, match=words):
        parse_set(text)


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def test_grid_order_values_and_tuple_forms(cfg):
    axes = [
        parse_set("chain.stiffness_nm_per_rad*=0.5,2"),
        parse_set("chain.damping_nms_per_rad[3]=0.001"),
        Axis("pump.amplitude_pa", (1e5, 2e5, 3e5)),
    ]
    cases = expand_cases(cfg, axes, RUN)
    assert len(cases) == 6 and [c.index for c in cases] == list(range(6))
    # the last axis varies fastest
    assert [c.inputs["pump.amplitude_pa"] for c in cases] == [1e5, 2e5, 3e5] * 2
    k0 = np.array(cfg.chain.stiffness_nm_per_rad)
    for c in cases:
        chain = c.spec["config"]["chain"]
        factor = c.inputs["chain.stiffness_nm_per_rad*"]
        np.testing.assert_allclose(chain["stiffness_nm_per_rad"], factor * k0, rtol=1e-15)
        assert chain["damping_nms_per_rad"][:3] == list(cfg.chain.damping_nms_per_rad[:3])
        assert chain["damping_nms_per_rad"][3] == 0.001
        assert c.spec["config"]["hydro"]["model"] == "standin"  # --water moved into the config
    assert len({c.key for c in cases}) == 6


def test_zip_pairs_values(cfg):
    axes = [Axis("pump.frequency_hz", (0.5, 1.0)), Axis("pump.amplitude_pa", (1e5, 2e5))]
    cases = expand_cases(cfg, axes, RUN, zipped=True)
    assert [tuple(c.inputs.values()) for c in cases] == [(0.5, 1e5), (1.0, 2e5)]
    with pytest.raises(InputError, match="--zip needs lists of equal length"):
        expand_cases(cfg, [*axes, Axis("hydro.wake_max_rows", (10, 20, 30))], RUN, zipped=True)


def test_no_axis_is_one_case_at_the_defaults(cfg):
    (case,) = expand_cases(cfg, [], Case(cycles=3))
    assert case.inputs == {} and config_from_spec(case.spec) == dataclasses.replace(
        cfg, directory=""
    )


@pytest.mark.parametrize(
    "text,words",
    [
        ("nope.x=1", "unknown section 'nope'"),
        ("chain.nope=1", "chain has no key 'nope'; it has: damping_nms_per_rad"),
        ("topics.pressure.nope=1", "topics.pressure has no key 'nope'"),
        ("topics.pressure=1", "is a mapping"),
        ("chain.stiffness_nm_per_rad=1", r"chain.stiffness_nm_per_rad\[i\]=.*\*=0.8:1.2:0.1"),
        ("chain.stiffness_nm_per_rad[4]=1", "index 4 is out of range; .* has 4 values"),
        ("chain.dt_s[0]=0.01", "is not a list"),
        ("hydro.wake_max_rows*=2", "not real-valued"),
        ("hydro.model*=2", "not real-valued"),
        # values: the checks of `fishtail-twin config`, naming the option and the value
        (
            "hydro.free_wake=maybe",
            r"--set hydro.free_wake=maybe: value 'maybe': hydro.yaml: "
            r"key 'free_wake': expected true/false",
        ),
        ("hydro.free_stream_speed_m_s=0,-0.1", r"value -0.1: hydro.yaml: .*value >= 0"),
        ("hydro.model=panel,water", "value 'water': .*expected one of"),
        ("hydro.wake_max_rows=10.5", "expected an integer"),
        ("chain.stiffness_nm_per_rad[1]=0", "chain.yaml: key 'stiffness_nm_per_rad': .*> 0"),
        ("chain.stiffness_nm_per_rad*=-1", "value -1"),
        ("topics.pressure.depth=0", "key 'pressure.depth'"),
        ("pump.amplitude_pa=400000", "amplitude_pa \\+ \\|bias_pa\\| <= rated_pressure_pa"),
    ],
)
def test_bad_key_or_value_is_refused_naming_it(cfg, text, words):
    with pytest.raises(InputError, match=words) as err:
        expand_cases(cfg, [parse_set(text)], RUN)
    assert "\n" not in str(err.value)


def test_every_combination_is_checked_before_anything_runs(cfg):
    # each value is fine alone; 300 kPa with a 50 kPa bias exceeds the rated pressure
    axes = [
        parse_set("pump.bias_pa=0,50000"),
        Axis("pump.amplitude_pa", (2e5, 3e5), source="--pressures 2e5,3e5"),
    ]
    with pytest.raises(
        InputError, match=r"--pressures 2e5,3e5: value 300000.0 \(with pump.bias_pa=50000\)"
    ):
        expand_cases(cfg, axes, RUN)


def test_cycles_are_checked_against_each_cases_ramp(cfg):
    with pytest.raises(InputError, match="--cycles must be at least 5 for pump.ramp_cycles = 3"):
        expand_cases(cfg, [parse_set("pump.ramp_cycles=1,3")], Case(cycles=4, water="standin"))


def test_a_key_swept_twice_is_refused(cfg):
    with pytest.raises(InputError, match="swept twice"):
        expand_cases(cfg, [parse_set("hydro.model=panel"), parse_set("hydro.model=standin")], RUN)


def test_case_key_changes_with_any_value_and_not_with_how_it_was_asked(cfg):
    spec = spec_from_config(cfg, Case(pressure_pa=2e5, cycles=3, water="standin"))
    (same,) = expand_cases(cfg, [Axis("pump.amplitude_pa", (200000,))], RUN)  # an int
    assert case_key(same.spec) == case_key(spec)
    reordered = {k: spec[k] for k in reversed(list(spec))}
    assert case_key(reordered) == case_key(spec)
    for section, key in [("robot", "fin_span_m"), ("topics", "markers_rate_hz"), ("chain", "dt_s")]:
        other = copy.deepcopy(spec)
        other["config"][section][key] *= 1.0 + 1e-12
        assert case_key(other) != case_key(spec), (section, key)
    other = copy.deepcopy(spec)
    other["run"]["cycles"] = 4.0
    assert case_key(other) != case_key(spec)
    other = copy.deepcopy(spec)
    other["code_version"] = "0.0.0+000000000000"
    assert case_key(other) != case_key(spec)
    assert code_version().startswith("0.1.0+") and len(code_version().split("+")[1]) == 12


def test_the_spec_rebuilds_the_config_exactly(cfg):
    spec = spec_from_config(cfg, Case(pressure_pa=1.5e5, frequency_hz=1.25, speed_m_s=0.05))
    rebuilt = config_from_spec(spec)
    assert rebuilt.pump.amplitude_pa == 1.5e5 and rebuilt.pump.frequency_hz == 1.25
    assert rebuilt.hydro.free_stream_speed_m_s == 0.05
    assert dataclasses.replace(rebuilt, pump=cfg.pump, hydro=cfg.hydro) == dataclasses.replace(
        cfg, directory=""
    )


def test_run_spec_is_a_pure_function_of_the_spec(cfg):
    (case,) = expand_cases(cfg, [Axis("pump.amplitude_pa", (3e5,))], RUN)
    a, b = run_spec(case.spec), run_spec(copy.deepcopy(case.spec))
    assert a["status"] == b["status"] == "ok"
    assert {k: a["stats"][k] for k in RESULT_KEYS} == {k: b["stats"][k] for k in RESULT_KEYS}
    for name, arr in a["record"].items():
        np.testing.assert_array_equal(arr, b["record"][name])


def test_run_spec_reports_a_failure_instead_of_raising(cfg):
    # 100 kHz: a whole run is shorter than one 20 ms step, a genuine run-time failure
    (case,) = expand_cases(cfg, [Axis("pump.frequency_hz", (1e5,))], RUN)
    out = run_spec(case.spec)
    assert out["status"] == "failed"
    assert out["error"].startswith("SimulationError: run too short for statistics")
    assert "Traceback" in out["traceback"] and out["task_time_s"] >= 0
    stale = dict(case.spec, code_version="0.0.0+000000000000")
    assert "install the same commit" in run_spec(stale)["error"]


def test_fit_parabola_recovers_coefficient():
    p = np.linspace(0, 300e3, 7)
    y = 2.0e-13 * p**2
    fit = fit_parabola(p, y)
    np.testing.assert_allclose(fit["a_n_per_pa2"], 2.0e-13, rtol=1e-12)
    np.testing.assert_allclose(fit["r2"], 1.0, rtol=1e-12)
    noisy = fit_parabola(p, y + 0.01 * y.max() * np.array([1, -1, 1, -1, 1, -1, 1]))
    assert 0.99 < noisy["r2"] < 1.0
    linear = fit_parabola(p, 1e-7 * p)  # a line is a poor parabola through the origin
    assert linear["r2"] < 0.98
