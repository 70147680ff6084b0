"""A file the commands cannot write is bad input: one line naming it, exit code 2, no
temporary file left, never a traceback."""

from __future__ import annotations

import json

import pytest

from conftest import EXAMPLES
from springleg import cli
from springleg.cli import main
from springleg.io.runs import MANIFEST, MARKER, META


def _cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_out_whose_figure_is_a_folder_is_one_line_exit_2(capsys, tmp_path):
    out = tmp_path / "run"
    argv = ("simulate", EXAMPLES / "edubot-tripod.toml", "--out", out, "--strides", 2)
    code, _, err = _cli(capsys, *argv)
    assert code == 0, err
    (out / "figure4.png").unlink()
    (out / "figure4.png").mkdir()  # something in the figure's place
    code, stdout, err = _cli(capsys, *argv)
    assert code == 2 and "Traceback" not in err
    lines = [ln for ln in err.splitlines() if "warning:" not in ln]
    assert len(lines) == 1 and f"cannot write '{out / 'figure4.png'}'" in lines[0]
    assert not [p for p in out.iterdir() if p.name.startswith(".figure4")]


def test_an_unwritable_file_anywhere_is_one_line_naming_it(capsys, tmp_path, monkeypatch):
    """The last net of main: an OSError from any writer is one line with its path."""

    def fails(args):
        raise PermissionError(13, "Permission denied", str(tmp_path / "x.csv"))

    monkeypatch.setitem(cli.COMMANDS, "simulate", fails)
    code, stdout, err = _cli(capsys, "simulate", EXAMPLES / "edubot-tripod.toml")
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and str(tmp_path / "x.csv") in err
    assert "Permission denied" in err and "Traceback" not in err


@pytest.mark.parametrize("name", ["map.nc", "map.png"])
def test_stability_map_out_whose_file_is_a_folder_is_one_line_exit_2(name, capsys, tmp_path):
    out = tmp_path / "map"
    argv = ("stability-map", EXAMPLES / "edubot-conservative.toml", "--x",
            "touchdown_angle_deg=20:30:2", "--y", "level_speed=0.5:1:2", "--out", out)  # fmt: skip
    code, _, err = _cli(capsys, *argv)
    assert code == 0, err
    (out / name).unlink()
    (out / name).mkdir()
    # the same run, unfinished (killed before its files were written): it is written again
    manifest = out / META / MANIFEST
    doc = json.loads(manifest.read_text())
    doc["status"] = "unfinished"
    manifest.write_text(json.dumps(doc))
    (out / MARKER).touch()
    code, stdout, err = _cli(capsys, *argv)
    lines = [ln for ln in err.splitlines() if "warning:" not in ln]
    assert code == 2 and "Traceback" not in err
    assert len(lines) == 1 and f"cannot write '{out / name}'" in lines[0]
