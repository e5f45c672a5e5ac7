"""``bag info`` / ``export`` / ``plot`` / ``recover`` on bags written here (no ROS graph)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from fishtail_twin.cli import main as cli
from fishtail_twin.config import load_config
from fishtail_twin.ros.bag.export import csv_name, export_csv
from fishtail_twin.ros.bag.info import bag_info, format_info
from fishtail_twin.ros.bag.plot import plot_bag


@pytest.fixture(scope="module")
def bag(tmp_path_factory, write_bag):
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


def test_cli_recover_then_info(tmp_path, capsys, write_bag):
    src = write_bag(tmp_path / "k", n=200, chunk_size=4096) / "k_0.mcap"
    data = src.read_bytes()
    src.write_bytes(data[: len(data) // 2])  # as if killed half way
    cut = src.read_bytes()
    assert cli(["bag", "info", str(src.parent), "--json"]) == 0
    before = json.loads(capsys.readouterr().out)
    assert before["damage"] and not before["files"][0]["indexed"]
    assert cli(["bag", "recover", str(src.parent), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["messages"] == before["message_count"] > 0
    assert report["path"] == str(tmp_path / "k_recovered") and report["recovered"]
    assert src.read_bytes() == cut  # the original is kept as it was
    assert cli(["bag", "info", report["path"], "--json"]) == 0
    after = json.loads(capsys.readouterr().out)
    assert after["files"][0]["indexed"] and not after["damage"]
    assert after["message_count"] == before["message_count"]
    # A second recover refuses to overwrite; an intact bag needs none.
    assert cli(["bag", "recover", str(src.parent)]) == 2
    assert "already exists" in capsys.readouterr().err
    assert cli(["bag", "recover", report["path"]]) == 0
    assert "nothing to recover" in capsys.readouterr().out


def test_recover_never_destroys_a_bag_it_cannot_salvage(tmp_path, capsys, write_bag):
    """A bag cut inside its first chunk holds nothing readable: recover says so (exit 3)
    and leaves the input byte for byte as it was (it used to replace it by an empty bag)."""
    src = write_bag(tmp_path / "h", n=100) / "h_0.mcap"  # one 768 KiB chunk: all or nothing
    src.write_bytes(src.read_bytes()[: src.stat().st_size // 2])
    cut = src.read_bytes()
    assert cli(["bag", "recover", str(src.parent)]) == 3
    err = capsys.readouterr().err
    assert "nothing to recover" in err and "input is unchanged" in err
    assert len(err.strip().splitlines()) == 1
    assert src.read_bytes() == cut and sorted(p.name for p in tmp_path.iterdir()) == ["h"]


@pytest.mark.parametrize("fraction", [0.5, 0.6], ids=["nothing-readable", "some-chunks"])
def test_export_of_a_truncated_bag_exports_the_readable_part_and_exits_3(
    tmp_path, capsys, fraction, write_bag
):
    chunk = 4096 if fraction == 0.6 else 786432
    src = write_bag(tmp_path / "e", n=200, chunk_size=chunk) / "e_0.mcap"
    src.write_bytes(src.read_bytes()[: int(src.stat().st_size * fraction)])
    assert cli(["bag", "export", str(src.parent), "--csv", str(tmp_path / "csv")]) == 3
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and "stopped at byte" in err[0] and "readable part only" in err[0]
    if fraction == 0.5:
        assert "0 messages" in err[0] and not (tmp_path / "csv").exists()
        return
    with open(tmp_path / "csv" / csv_name("/fishtail/joint_states")) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) > 50 and [float(r["position[0]"]) for r in rows] == list(range(len(rows)))
    assert f"{len(rows)} rows" in captured.out
