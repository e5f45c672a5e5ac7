"""``bag info`` / ``export`` / ``plot`` / ``recover`` on bags written here (no ROS graph)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from test_bag_writer import write_bag

from fishtail_twin.cli import main as cli
from fishtail_twin.config import load_config
from fishtail_twin.ros.bag.export import csv_name, export_csv
from fishtail_twin.ros.bag.info import bag_info, format_info
from fishtail_twin.ros.bag.plot import plot_bag


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    # 100 JointState + 100 WrenchStamped, log times 0, 10 ms, ..., 990 ms
    return write_bag(tmp_path_factory.mktemp("tools") / "run", n=100, chunk_size=4096)


def test_info_json(bag, capsys):
    assert cli(["bag", "info", str(bag), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert set(info) >= {"topics", "duration_s", "start_ns", "end_ns", "files"}
    assert [(t["name"], t["count"]) for t in info["topics"]] == [
        ("/fishtail/hydro/wrench", 100),
        ("/fishtail/joint_states", 100),
    ]
    np.testing.assert_allclose(info["duration_s"], 0.99, rtol=1e-12)  # 99 steps of 10 ms
    np.testing.assert_allclose(info["topics"][0]["rate_hz"], 100 / 0.99, rtol=1e-12)
    assert (info["start_ns"], info["end_ns"]) == (0, 990_000_000)
    assert info["files"][0]["indexed"] and info["files"][0]["compression"] == "zstd"
    assert "Topic: /fishtail/joint_states | Type: sensor_msgs/msg/JointState | Count: 100" in (
        format_info(bag_info(bag))
    )


def test_export_csv_flattens_numeric_fields(bag, tmp_path):
    result = export_csv(bag, tmp_path / "csv")
    assert result["rows"] == {"/fishtail/joint_states": 100, "/fishtail/hydro/wrench": 100}
    with open(tmp_path / "csv" / csv_name("/fishtail/joint_states")) as fh:
        rows = list(csv.DictReader(fh))
    assert "name[0]" not in rows[0] and "header.frame_id" not in rows[0]  # strings left out
    for i in (0, 42, 99):
        assert int(rows[i]["log_time_ns"]) == i * 10_000_000
        assert float(rows[i]["position[2]"]) == i + 0.2  # written as i + k/10, exact repr
        assert float(rows[i]["effort[3]"]) == 0.5 * i + 3
    with open(tmp_path / "csv" / csv_name("/fishtail/hydro/wrench")) as fh:
        rows = list(csv.DictReader(fh))
    assert float(rows[7]["wrench.force.x"]) == 7 / 1000
    assert float(rows[7]["wrench.torque.z"]) == 14.0


def test_plot_writes_a_png(bag, tmp_path):
    out = plot_bag(bag, tmp_path / "fig.png", load_config().topics)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_errors_are_one_line_with_exit_2(tmp_path, capsys):
    assert cli(["bag", "info", str(tmp_path / "missing")]) == 2
    (tmp_path / "x.mcap").write_bytes(b"0123456789")
    assert cli(["bag", "recover", str(tmp_path / "x.mcap")]) == 2
    err = capsys.readouterr().err
    assert "no such bag" in err and "not an MCAP file" in err and "Traceback" not in err


def test_cli_recover_then_info(tmp_path, capsys):
    src = write_bag(tmp_path / "k", n=200, chunk_size=4096) / "k_0.mcap"
    data = src.read_bytes()
    src.write_bytes(data[: len(data) // 2])  # as if killed half way
    assert cli(["bag", "info", str(src.parent), "--json"]) == 0
    before = json.loads(capsys.readouterr().out)
    assert before["damage"] and not before["files"][0]["indexed"]
    assert cli(["bag", "recover", str(src.parent), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["messages"] == before["message_count"] > 0
    assert cli(["bag", "info", str(src.parent), "--json"]) == 0
    after = json.loads(capsys.readouterr().out)
    assert after["files"][0]["indexed"] and not after["damage"]
    assert after["message_count"] == before["message_count"]
