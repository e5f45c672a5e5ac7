"""``fishtail-twin urdf``: stdout or a file, the same text as :func:`tail_urdf`."""

from __future__ import annotations

from fishtail_twin.cli import main
from fishtail_twin.config import load_config
from fishtail_twin.ros.description.urdf import tail_urdf


def test_urdf_to_stdout_and_file(tmp_path, capsys):
    assert main(["urdf"]) == 0
    assert capsys.readouterr().out == tail_urdf(load_config())
    out = tmp_path / "sub" / "tail.urdf"
    assert main(["urdf", "-o", str(out)]) == 0
    assert out.read_text() == tail_urdf(load_config())


def test_urdf_unwritable_path_is_one_line_exit_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["urdf", "-o", str(blocker / "tail.urdf")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fishtail-twin urdf: error:")
