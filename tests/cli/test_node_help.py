"""``fishtail-twin node NAME --help`` prints that node's options and exits 0 (every command
has --help; it used to be refused as an unexpected argument, exit 2)."""

from __future__ import annotations

import pytest

from fishtail_twin.cli import main


@pytest.mark.parametrize("name", ["pump", "dynamics", "hydro", "recorder", "foxglove"])
def test_node_help(name, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["node", name, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: fishtail-twin node {name}")
    assert "--ros-args" in out
    if name == "recorder":
        assert "--topics" in out and "-o OUTPUT" in out


def test_dimensionless_range_error_names_no_unit(tmp_path):
    from fishtail_twin.config import config_variant, load_config
    from fishtail_twin.errors import ConfigError

    with pytest.raises(ConfigError) as exc:
        load_config(config_variant(tmp_path / "c", hydro={"fin_panels_spanwise": 0}))
    assert "fin_panels_spanwise" in str(exc.value) and "(in 1)" not in str(exc.value)
    assert ">= 1" in str(exc.value)
