"""partvtk refuses bad input with one line on stderr, exit 1, and no partial output file."""
from __future__ import annotations

import shutil

import pytest

from conftest import FIXTURES
from partvtk.cli import main

DATA = FIXTURES / "solver" / "cylinder_entry_2d" / "data"


def _run(capsys, argv):
    rc = main([str(a) for a in argv])
    err = capsys.readouterr().err
    return rc, err


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("partvtk: ") and "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("extra,expect", [
    (["-onlymk:20", "-savecsv", "{o}/B"], 'Parameter "-onlymk:20" unrecognised or invalid'),
    (["-savecsv", "{o}/B", "-onlymk:99"], "mk 99 does not exist"),
    (["-savecsv", "{o}/B", "-vars:+foo"], "unknown name 'foo'"),
    (["-savecsv", "{o}/B", "-onlytype:-all"], "selects no particle type"),
    (["-savecsv", "{o}/B", "-onlytype:-all,+fluid", "-onlymk:20"], "nothing could be selected"),
    (["-savecsv", "{o}/B", "-onlypos:1:0:0:0:0:0"], "each min <= max"),
    (["-savecsv", "{o}/B", "-onlymk:20-x"], "list of integers"),
    (["-savecsv", "{o}/B", "-bogus"], 'Parameter "-bogus" unrecognised or invalid'),
    (["-savecsv"], "expected a file or folder name"),
])
def test_bad_options(tmp_path, capsys, extra, expect):
    argv = ["-dirdata", DATA] + [a.format(o=tmp_path / "o") for a in extra]
    rc, err = _run(capsys, argv)
    assert rc == 1
    assert expect in _one_line(err)
    assert not (tmp_path / "o").exists()


def test_missing_folder_and_folder_without_parts(tmp_path, capsys):
    rc, err = _run(capsys, ["-dirdata", tmp_path / "nope", "-savevtk", tmp_path / "A"])
    assert rc == 1 and "data folder not found" in _one_line(err)
    (tmp_path / "empty").mkdir()
    rc, err = _run(capsys, ["-dirdata", tmp_path / "empty", "-savevtk", tmp_path / "A"])
    assert rc == 1 and "no Part_NNNN.bi4 files" in _one_line(err)


def test_truncated_part_stops_there(tmp_path, capsys):
    """Like PartVTK: parts before the bad file are written, nothing of it, no stats file."""
    data = tmp_path / "data"
    shutil.copytree(DATA, data)
    bad = data / "Part_0002.bi4"
    bad.chmod(0o644)
    bad.write_bytes(bad.read_bytes()[:50000])
    rc, err = _run(capsys, ["-dirdata", data, "-savecsv", tmp_path / "o" / "B"])
    assert rc == 1
    line = _one_line(err)
    assert "Part_0002.bi4" in line and "truncated" in line
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["B_0000.csv", "B_0001.csv"]


def test_corrupt_part_header(tmp_path, capsys):
    data = tmp_path / "data"
    shutil.copytree(DATA, data)
    bad = data / "Part_0000.bi4"
    bad.chmod(0o644)
    raw = bytearray(bad.read_bytes())
    raw[0:9] = b"#NotJBD  "
    bad.write_bytes(bytes(raw))
    rc, err = _run(capsys, ["-dirdata", data, "-savevtk", tmp_path / "o" / "A"])
    assert rc == 1 and "Part_0000.bi4" in _one_line(err)
    assert not list((tmp_path / "o").glob("*.vtk"))
