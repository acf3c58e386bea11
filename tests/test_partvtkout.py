"""partvtkout on real DualSPHysics 5.4 output gives what the real PartVTKOut gave (fixtures/tools).

The fixture command (fixtures/README.md, dambreak_2d: 116 fluid particles left over the low
left wall) is ``PartVTKOut -dirdata out/data -savevtk tools/PartFluidOut -savecsv
tools/PartFluidOut -saveresume tools/PartFluidOut_Resume``. VTK files must be byte-identical, the
resume CSV too (the real tool wrote it with LF), the particle CSV once the CRLF line ends of the
Windows build are made LF.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from vtk.util.numpy_support import vtk_to_numpy

from conftest import FIXTURES
from dsph.vtkio import read_polydata
from partvtk.partvtkout import main

DATA = FIXTURES / "solver" / "dambreak_2d" / "data"
EMPTY = FIXTURES / "solver" / "cylinder_fall_2d" / "data"  # header-only PartOut_000.obi4
REAL = FIXTURES / "tools" / "dambreak_2d"
NPARTS = 5
RESUME_HEADER = "Part;TimeStep [s];Nout;Nout_Pos;Nout_Rhop;Nout_Vel;Nout_Unknown"
CSV_HEADER = ("Pos.x [m];Pos.y [m];Pos.z [m];PartOut;Motive;Idp;Vel.x [m/s];Vel.y [m/s];Vel.z [m/s];"
              "Rhop [kg/m^3];")
BIN = Path(sys.executable).parent


def _lf(path: Path) -> bytes:
    return path.read_bytes().replace(b"\r\n", b"\n")


def _arrays(path: Path) -> dict[str, np.ndarray]:
    poly = read_polydata(path)
    pd = poly.GetPointData()
    out = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    out["Pos"] = vtk_to_numpy(poly.GetPoints().GetData())
    return out


def _run(tmp_path: Path, *args: str, data: Path = DATA) -> int:
    return main(["-dirdata", str(data), *[a.format(o=tmp_path) for a in args]])


def test_fixture_command_gives_the_real_files(tmp_path, capsys):
    assert _run(tmp_path, "-savevtk", "{o}/PartFluidOut", "-savecsv", "{o}/PartFluidOut",
                "-saveresume", "{o}/PartFluidOut_Resume") == 0
    expected = sorted(p.name for p in REAL.glob("PartFluidOut*"))
    assert sorted(p.name for p in tmp_path.iterdir()) == expected
    assert len(expected) == NPARTS + 2
    for name in expected:
        ours, real = tmp_path / name, REAL / name
        if name.endswith(".vtk") or name.endswith("_Resume.csv"):
            assert ours.read_bytes() == real.read_bytes(), name
        else:
            assert _lf(ours) == _lf(real), name
    log = capsys.readouterr().out
    assert "Last PART with excluded particles: 4" in log
    assert [ln.split("np:")[1] for ln in log.splitlines() if ln.startswith("SaveVTK>")] == \
        ["0", "27", "47", "76", "116"]


def test_fixture_values_are_consistent(tmp_path):
    """What the files mean: the VTK of PART k holds the CSV rows with PartOut <= k; the resume
    counts the rows per PART and motive (all 116 left by position)."""
    assert _run(tmp_path, "-savevtk", "{o}/F", "-savecsv", "{o}/F", "-saveresume", "{o}/R") == 0
    lines = (tmp_path / "F.csv").read_text().splitlines()
    assert lines[0] == CSV_HEADER and len(lines) == 117 and all(ln.endswith(";") for ln in lines)
    rows = np.array([ln.split(";")[:-1] for ln in lines[1:]], dtype=float)
    resume = (tmp_path / "R.csv").read_text().splitlines()
    assert resume[0] == RESUME_HEADER
    nout = [int(r.split(";")[2]) for r in resume[1:]]
    assert nout == [int(np.count_nonzero(rows[:, 3] == k)) for k in range(NPARTS)] == [0, 27, 20, 29, 40]
    assert (rows[:, 4] == 1).all() and [r.split(";")[3] for r in resume[1:]] == [str(n) for n in nout]
    for k in range(1, NPARTS):
        a = _arrays(tmp_path / f"F_{k:04d}.vtk")
        sel = rows[rows[:, 3] <= k]
        np.testing.assert_array_equal(a["PartOut"], sel[:, 3])
        np.testing.assert_array_equal(a["Idp"], sel[:, 5])
        np.testing.assert_allclose(a["Pos"], sel[:, :3], rtol=1e-7)
        np.testing.assert_allclose(a["Vel"], sel[:, 6:9], rtol=1e-7, atol=1e-12)
        np.testing.assert_allclose(a["Rhop"], sel[:, 9], rtol=1e-7)
        assert a["PartOut"].dtype == np.uint16 and a["Motive"].dtype == np.uint8


def test_script_spelling_dirin_and_SaveResume(tmp_path):
    """DualSPHysics scripts: ``-dirin <dir> -savevtk <base> -SaveResume <base>``."""
    assert main(["-dirin", str(DATA), "-savevtk", f"{tmp_path}/PartFluidOut",
                 "-SaveResume", f"{tmp_path}/_ResumeFluidOut"]) == 0
    assert (tmp_path / "_ResumeFluidOut.csv").read_bytes() == (REAL / "PartFluidOut_Resume.csv").read_bytes()
    for k in range(NPARTS):
        name = f"PartFluidOut_{k:04d}.vtk"
        assert (tmp_path / name).read_bytes() == (REAL / name).read_bytes()


def test_onlynew_keeps_the_particles_of_each_part(tmp_path):
    assert _run(tmp_path, "-onlynew", "-savevtk", "{o}/N") == 0
    for k in range(1, NPARTS):
        ours, real = _arrays(tmp_path / f"N_{k:04d}.vtk"), _arrays(REAL / f"PartFluidOut_{k:04d}.vtk")
        keep = real["PartOut"] == k
        assert set(ours) == set(real)
        for name in real:
            np.testing.assert_array_equal(ours[name], real[name][keep], err_msg=name)
    # PART 0 excluded nothing: the same one-dummy-point file as the real one
    assert (tmp_path / "N_0000.vtk").read_bytes() == (REAL / "PartFluidOut_0000.vtk").read_bytes()


def test_first_last_select_parts(tmp_path):
    assert _run(tmp_path, "-first:2", "-last:3", "-savevtk", "{o}/F", "-savecsv", "{o}/F",
                "-saveresume", "{o}/R") == 0
    assert sorted(p.name for p in tmp_path.glob("F_*.vtk")) == ["F_0002.vtk", "F_0003.vtk"]
    for k in (2, 3):  # still accumulated from PART 0
        assert (tmp_path / f"F_{k:04d}.vtk").read_bytes() == (REAL / f"PartFluidOut_{k:04d}.vtk").read_bytes()
    real_resume = (REAL / "PartFluidOut_Resume.csv").read_text().splitlines()
    assert (tmp_path / "R.csv").read_text().splitlines() == [real_resume[0]] + real_resume[3:5]
    real_csv = _lf(REAL / "PartFluidOut.csv").decode().splitlines()
    assert (tmp_path / "F.csv").read_text().splitlines() == \
        [real_csv[0]] + [r for r in real_csv[1:] if r.split(";")[3] in ("2", "3")]


def test_csvsep_and_option_file(tmp_path):
    opt = tmp_path / "opts.txt"
    opt.write_text(f"# PartVTKOut options\n-dirdata {DATA}\n-csvsep:1  # comma\n")
    assert main(["-opt", str(opt), "-saveresume", str(tmp_path / "R")]) == 0
    real = (REAL / "PartFluidOut_Resume.csv").read_text().replace(";", ",")
    assert (tmp_path / "R.csv").read_text() == real


def test_run_without_excluded_particles(tmp_path):
    """Header-only PartOut_000.obi4 (nothing left the domain): PART 0 only, as assumed in the
    module docstring (the official scripts run PartVTKOut on such runs and stop on an error)."""
    assert (EMPTY / "PartOut_000.obi4").stat().st_size == 584
    assert _run(tmp_path, "-savevtk", "{o}/F", "-savecsv", "{o}/F", "-saveresume", "{o}/R",
                data=EMPTY) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["F.csv", "F_0000.vtk", "R.csv"]
    assert (tmp_path / "F_0000.vtk").read_bytes() == (REAL / "PartFluidOut_0000.vtk").read_bytes()
    assert (tmp_path / "R.csv").read_text() == RESUME_HEADER + "\n0;0.000000;0;0;0;0;0\n"
    assert (tmp_path / "F.csv").read_text() == CSV_HEADER + "\n"


def _fails(capsys, argv, *words) -> str:
    assert main([str(a) for a in argv]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("partvtkout: "), err
    assert "Traceback" not in err[0]
    for w in words:
        assert w in err[0], err[0]
    return err[0]


def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    outs = ["-savevtk", out / "F", "-savecsv", out / "F", "-saveresume", out / "R"]
    _fails(capsys, ["-dirdata", tmp_path / "nowhere", *outs], "nowhere", "data folder not found")
    nopartout = tmp_path / "data"
    nopartout.mkdir()
    shutil.copy(DATA / "Part_Head.ibi4", nopartout)
    _fails(capsys, ["-dirdata", nopartout, *outs], str(nopartout / "PartOut_000.obi4"), "not found")
    _fails(capsys, ["-dirdata", DATA, *outs, "-foo:1"], 'Parameter "-foo:1" unrecognised or invalid')
    _fails(capsys, ["-dirdata", DATA, "-filedata", DATA / "Part_0001.bi4", *outs],
           'Parameter "-filedata" unrecognised or invalid')
    _fails(capsys, ["-dirdata", DATA, "-onlypos:0:0:0:1:1:1", *outs], "not implemented")
    _fails(capsys, ["-dirdata", DATA, "-savevtk"], 'Parameter "-savevtk"', "file or folder name")
    _fails(capsys, ["-dirdata", DATA], "no output")
    _fails(capsys, ["-dirdata", DATA, "-first:5", *outs], "no PART matches", "0..4")
    _fails(capsys, ["-dirdata", DATA, "-createdirs:0", *outs], str(out), "not found")
    assert not out.exists()
    # A damaged PartOut file: the file and the byte named; earlier outputs are left as they were.
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "PartOut_000.obi4").write_bytes((DATA / "PartOut_000.obi4").read_bytes()[:3000])
    out.mkdir()
    (out / "R.csv").write_text("old")
    _fails(capsys, ["-dirdata", cut, *outs], str(cut / "PartOut_000.obi4"), "truncated")
    assert [p.name for p in out.iterdir()] == ["R.csv"] and (out / "R.csv").read_text() == "old"


def test_help_and_no_arguments(capsys):
    assert main(["-h"]) == 0
    assert "partvtkout" in capsys.readouterr().out
    assert main([]) == 1
    assert capsys.readouterr().out.strip()


def _command(kind: str) -> list[str]:
    return [sys.executable, "-m", "partvtk.partvtkout"] if kind == "module" else [str(BIN / "partvtkout")]


@pytest.mark.parametrize("kind", ["module", "console script"])
def test_command_line(tmp_path, kind):
    if kind != "module" and not (BIN / "partvtkout").exists():
        pytest.skip("console script partvtkout not installed (pip install -e . after adding it)")
    r = subprocess.run(_command(kind) + ["-dirdata", str(DATA), "-saveresume", str(tmp_path / "R")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "SaveResume>" in r.stdout
    assert (tmp_path / "R.csv").read_bytes() == (REAL / "PartFluidOut_Resume.csv").read_bytes()
    r = subprocess.run(_command(kind) + ["-dirdata", str(DATA), "-bogus"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and r.stderr.startswith(
        'partvtkout: Parameter "-bogus" unrecognised or invalid: not an option of partvtkout, which takes '
        '-dirdata, -dirin,')
