"""measuretool refuses bad input with one line on stderr, exit 1, and writes no CSV."""
from __future__ import annotations

import shutil

import pytest

from conftest import FIXTURES
from measuretool.cli import main

DATA = FIXTURES / "solver" / "cylinder_entry_2d" / "data"
PTS = FIXTURES / "tools" / "cylinder_entry_2d" / "pts.txt"


def _fails(capsys, argv, expect):
    assert main([str(a) for a in argv]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("measuretool: ") and expect in err[0], err


@pytest.mark.parametrize("extra,expect", [
    (["-onlymk:99"], "mk 99 does not exist"),
    (["-vars:+foo"], "unknown name 'foo'"),
    (["-onlytype:-all,+fluid", "-onlymk:20"], "nothing could be selected"),
    (["-onlytype:-all"], "selects no particle type"),
    (["-kclimit:-1"], "expected a positive value"),
    (["-trackmk:77"], "mk 77 does not exist"),
    (["-vars:-all"], "nothing to measure"),
])
def test_bad_options(tmp_path, capsys, extra, expect):
    _fails(capsys, ["-dirdata", DATA, "-points", PTS, *extra, "-savecsv", tmp_path / "o" / "M"], expect)
    assert not list(tmp_path.rglob("*.csv"))


def test_points_file_syntax_error_gives_its_line(tmp_path, capsys):
    bad = tmp_path / "pts.txt"
    bad.write_text("POINTS\n0.3 0 0.15\n0.5 0\n")
    _fails(capsys, ["-dirdata", DATA, "-points", bad, "-savecsv", tmp_path / "M"], f"{bad}:3: POINTS:")


def test_missing_inputs(tmp_path, capsys):
    _fails(capsys, ["-dirdata", tmp_path / "nope", "-points", PTS, "-savecsv", tmp_path / "M"],
           "data folder not found")
    (tmp_path / "empty").mkdir()
    _fails(capsys, ["-dirdata", tmp_path / "empty", "-points", PTS, "-savecsv", tmp_path / "M"],
           "no Part_NNNN.bi4 files")
    _fails(capsys, ["-dirdata", DATA, "-savecsv", tmp_path / "M"], "no measuring points")
    _fails(capsys, ["-dirdata", DATA, "-points", tmp_path / "none.txt", "-savecsv", tmp_path / "M"],
           "No such file")


def test_truncated_part_leaves_no_csv(tmp_path, capsys):
    data = tmp_path / "data"
    shutil.copytree(DATA, data)
    bad = data / "Part_0003.bi4"
    bad.chmod(0o644)
    bad.write_bytes(bad.read_bytes()[:1000])
    _fails(capsys, ["-dirdata", data, "-points", PTS, "-savecsv", tmp_path / "o" / "M"], "Part_0003.bi4")
    assert not list((tmp_path / "o").glob("*"))
