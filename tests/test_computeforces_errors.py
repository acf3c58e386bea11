"""computeforces refuses bad input with one line on stderr, exit 1, and writes no CSV."""
from __future__ import annotations

import shutil

import pytest

from conftest import FIXTURES
from measuretool.computeforces_cli import main

DATA = FIXTURES / "solver" / "cylinder_entry_2d" / "data"
FALL = FIXTURES / "solver" / "cylinder_fall_2d" / "data"


def _fails(capsys, argv, expect):
    assert main([str(a) for a in argv]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("computeforces: ") and expect in err[0], err


@pytest.mark.parametrize("data,extra,expect", [
    (DATA, ["-onlymk:99"], "mk 99 does not exist"),
    (DATA, [], "no boundary selection"),
    (DATA, ["-onlymk:1"], "select no boundary particle"),
    (DATA, ["-onlymk:10,20", "-onlytype:-all,+fluid"], "nothing could be selected"),
    (DATA, ["-onlymk:20", "-balance"], "not implemented"),
    (DATA, ["-onlymk:20", "-cs:1000:0:0.1"], "v != 0"),
    (DATA, ["-onlymk:20", "-viscoart:-1"], "viscosity >= 0"),
    (FALL, ["-onlymk:10,60"], "mixes floating particles"),
])
def test_bad_options(tmp_path, capsys, data, extra, expect):
    _fails(capsys, ["-dirdata", data, *extra, "-savecsv", tmp_path / "o" / "F"], expect)
    assert not list(tmp_path.rglob("*.csv"))


def test_truncated_part_leaves_no_csv(tmp_path, capsys):
    data = tmp_path / "data"
    shutil.copytree(DATA, data)
    bad = data / "Part_0004.bi4"
    bad.chmod(0o644)
    bad.write_bytes(bad.read_bytes()[:-10])
    _fails(capsys, ["-dirdata", data, "-onlymk:20", "-savecsv", tmp_path / "o" / "F"], "Part_0004.bi4")
    assert not list(tmp_path.rglob("*.csv"))


def test_bad_gauge_csv(tmp_path, capsys):
    g = tmp_path / "g.csv"
    g.write_text("t;f\n0;1\n")
    _fails(capsys, ["-gaugecsv", g, "-cs:1000:5:0.1", "-contact:0", "-savecsv", tmp_path / "C"],
           f"{g}:1: expected the force-gauge columns")
    _fails(capsys, ["-gaugecsv", g, "-savecsv", tmp_path / "C"], "needs -cs")
